// The GNSS measurement model, written once for the filters and the smoothers
// (docs/estimators.md, docs/measurements.md). h(x) is templated on the scalar so a Ceres factor
// can autodiff it and the kinds `gnss_position` and `gnss_velocity` (core/measurement.h) are
// built on it; the filter uses the analytic Jacobians below, which
// tests/core/gnss_measurement_test.cc checks against ceres::Jet derivatives of the same h.
//
// World frame w: ECEF in the full Earth model, the flat NED plane in flat-Earth mode. With the
// IMU at p_w, attitude R_wb, velocity v_w and body rate w.r.t. the Earth w_eb_b, the antenna at
// lever arm l_b (m, in b) is at and moves with
//   p_ant = p_w + R_wb l_b,        v_ant = v_w + R_wb (w_eb_b x l_b).
#pragma once

#include <Eigen/Core>

#include "seanav/core/earth_model.h"
#include "seanav/core/measurement.h"
#include "seanav/core/state.h"

namespace seanav {

// The lever arm l_b a constant (double) or, with the lever_arm block, of the state's scalar.
template <typename T, typename L = double>
Eigen::Matrix<T, 3, 1> AntennaPosition(const Eigen::Matrix<T, 3, 1>& p_w,
                                       const Eigen::Matrix<T, 3, 3>& R_wb,
                                       const Eigen::Matrix<L, 3, 1>& l_b) {
  return p_w + R_wb * l_b.template cast<T>();
}

template <typename T, typename L = double>
Eigen::Matrix<T, 3, 1> AntennaVelocity(const Eigen::Matrix<T, 3, 1>& v_w,
                                       const Eigen::Matrix<T, 3, 3>& R_wb,
                                       const Eigen::Matrix<T, 3, 1>& w_eb_b,
                                       const Eigen::Matrix<L, 3, 1>& l_b) {
  return v_w + R_wb * w_eb_b.cross(l_b.template cast<T>());
}

/// The filter's view of one GNSS fix: innovation y = z - h(x_est) in NED at the predicted
/// antenna (m or m/s) and its Jacobian H (3 x 15, conventions' error order) with respect to
/// the error state (true minus estimate), so y ~ H dx + noise.
struct GnssLinearization {
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
};

/// Position fix z (antenna lat, lon rad, h m). w_eb_b is not needed for position.
GnssLinearization LinearizeGnssPosition(const EarthModel& earth, const NavState& x,
                                        const Eigen::Vector3d& l_b, const earth::Geodetic& z);
/// The same with the fix in the world frame, z_w = GnssFixInWorld(earth, z).
GnssLinearization LinearizeGnssPositionWorld(const EarthModel& earth, const NavState& x,
                                             const Eigen::Vector3d& l_b,
                                             const Eigen::Vector3d& z_w);
/// A fix's antenna position in the world frame: ECEF (m), or NED (m) in the flat plane.
Eigen::Vector3d GnssFixInWorld(const EarthModel& earth, const earth::Geodetic& z);

/// Velocity fix z_v (antenna, NED at the antenna, m/s). w_ib_b: the bias-corrected gyro rate
/// (rad/s) at the fix time; w_eb_b = w_ib_b - C_bn w_ie_n.
GnssLinearization LinearizeGnssVelocity(const EarthModel& earth, const NavState& x,
                                        const Eigen::Vector3d& l_b, const Eigen::Vector3d& w_ib_b,
                                        const Eigen::Vector3d& z_v);

// ---- The two GNSS kinds ------------------------------------------------------------------

/// `gnss_position`: z = the antenna fix in w (GnssFixInWorld); innovation in NED (m) in the n of
/// the context, y = C_nw (z_w - p_ant).
struct GnssPositionFunctor : MeasurementFunctor<3> {
  Eigen::Vector3d l_b = Eigen::Vector3d::Zero();  ///< lever arm, IMU to antenna, in b (m)
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext&) const {
    return AntennaPosition<T>(x.p_w, x.R_wb, l_b);
  }
  /// With the lever arm l_b + dl_b (the lever_arm block's correction).
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext&,
                                 const Eigen::Matrix<T, 3, 1>& dl_b) const {
    return AntennaPosition<T>(x.p_w, x.R_wb, Eigen::Matrix<T, 3, 1>(l_b.cast<T>() + dl_b));
  }
  template <typename T>
  Eigen::Matrix<T, 3, 1> Innovation(const Eigen::Vector3d& z_w, const Eigen::Matrix<T, 3, 1>& h,
                                    const MeasurementContext& c) const {
    return c.C_nw.cast<T>() * (z_w.cast<T>() - h);
  }
};

/// `gnss_velocity`: z = the antenna velocity, NED (m/s); h = the antenna velocity in w, with
/// w_eb_b = (w_ib_b - (b_g - bias_removed)) - R_wb^T w_ie_w from the context's gyro rate;
/// y = z - C_nw h.
struct GnssVelocityFunctor : MeasurementFunctor<3> {
  Eigen::Vector3d l_b = Eigen::Vector3d::Zero();  ///< lever arm, IMU to antenna, in b (m)
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    return AntennaVelocity<T>(x.v_w, x.R_wb, EarthRelativeRate(x, c), l_b);
  }
  /// With the lever arm l_b + dl_b (the lever_arm block's correction).
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext& c,
                                 const Eigen::Matrix<T, 3, 1>& dl_b) const {
    return AntennaVelocity<T>(x.v_w, x.R_wb, EarthRelativeRate(x, c),
                              Eigen::Matrix<T, 3, 1>(l_b.cast<T>() + dl_b));
  }
  /// w_eb_b from the context's gyro rate at the state's bias.
  template <typename T>
  static Eigen::Matrix<T, 3, 1> EarthRelativeRate(const StateView<T>& x,
                                                  const MeasurementContext& c) {
    return (c.w_ib_b.cast<T>() - (x.b_g - c.bias_removed.gyro.cast<T>())) -
           x.R_wb.transpose() * c.w_ie_w.cast<T>();
  }
  template <typename T>
  Eigen::Matrix<T, 3, 1> Innovation(const Eigen::Vector3d& z_n, const Eigen::Matrix<T, 3, 1>& h,
                                    const MeasurementContext& c) const {
    return z_n.cast<T>() - c.C_nw.cast<T>() * h;
  }
};

/// The GNSS position kind. The filter's linearization is the analytic one above
/// (LinearizeGnssPositionWorld: NED at the predicted antenna); the tangent one autodiffs h.
class GnssPositionModel : public AutoDiffMeasurementModel<GnssPositionFunctor> {
 public:
  explicit GnssPositionModel(const Eigen::Vector3d& l_b);
  Eigen::VectorXd FilterInnovation(const EarthModel& earth, const NominalState& x,
                                   const MeasurementContext& c, const Eigen::VectorXd& z,
                                   Eigen::MatrixXd* H) const override;
};

/// The GNSS velocity kind; the filter's linearization is LinearizeGnssVelocity with the
/// context's gyro rate as the filter propagated it (corrected by the bias estimate at that time;
/// a position update at the same epoch that moved the estimate is not fed back into the rate).
class GnssVelocityModel : public AutoDiffMeasurementModel<GnssVelocityFunctor> {
 public:
  explicit GnssVelocityModel(const Eigen::Vector3d& l_b);
  Eigen::VectorXd FilterInnovation(const EarthModel& earth, const NominalState& x,
                                   const MeasurementContext& c, const Eigen::VectorXd& z,
                                   Eigen::MatrixXd* H) const override;
};

}  // namespace seanav
