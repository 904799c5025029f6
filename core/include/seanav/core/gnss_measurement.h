// The GNSS measurement model, written once for the filters and the smoothers
// (docs/estimators.md). h(x) is templated on the scalar so a Ceres factor can autodiff it; the
// filter uses the analytic Jacobians below, which tests/core/gnss_measurement_test.cc checks
// against ceres::Jet derivatives of the same h.
//
// World frame w: ECEF in the full Earth model, the flat NED plane in flat-Earth mode. With the
// IMU at p_w, attitude R_wb, velocity v_w and body rate w.r.t. the Earth w_eb_b, the antenna at
// lever arm l_b (m, in b) is at and moves with
//   p_ant = p_w + R_wb l_b,        v_ant = v_w + R_wb (w_eb_b x l_b).
#pragma once

#include <Eigen/Core>

#include "seanav/core/earth_model.h"
#include "seanav/core/state.h"

namespace seanav {

template <typename T>
Eigen::Matrix<T, 3, 1> AntennaPosition(const Eigen::Matrix<T, 3, 1>& p_w,
                                       const Eigen::Matrix<T, 3, 3>& R_wb,
                                       const Eigen::Vector3d& l_b) {
  return p_w + R_wb * l_b.cast<T>();
}

template <typename T>
Eigen::Matrix<T, 3, 1> AntennaVelocity(const Eigen::Matrix<T, 3, 1>& v_w,
                                       const Eigen::Matrix<T, 3, 3>& R_wb,
                                       const Eigen::Matrix<T, 3, 1>& w_eb_b,
                                       const Eigen::Vector3d& l_b) {
  return v_w + R_wb * w_eb_b.cross(l_b.cast<T>());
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

/// Velocity fix z_v (antenna, NED at the antenna, m/s). w_ib_b: the bias-corrected gyro rate
/// (rad/s) at the fix time; w_eb_b = w_ib_b - C_bn w_ie_n.
GnssLinearization LinearizeGnssVelocity(const EarthModel& earth, const NavState& x,
                                        const Eigen::Vector3d& l_b, const Eigen::Vector3d& w_ib_b,
                                        const Eigen::Vector3d& z_v);

}  // namespace seanav
