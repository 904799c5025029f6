// The GNSS velocity factor (docs/preintegration.md): one antenna velocity fix against one
// smoother state, autodiffed through core's AntennaVelocity (the model the filter's
// LinearizeGnssVelocity uses, docs/estimators.md).
//
// Parameter blocks: q_wb (4, Eigen order x y z w, RightQuaternionManifold), v_w (3, m/s),
// b_g (3, rad/s). World frame as in GnssPositionFactor: ECEF (q_eb, v_e) or the flat NED plane
// (q_nb, v_n). The body rate with respect to the Earth is
//   w_eb_b = (w_ib_b - b_g) - R_wb^T w_ie_w,   w_ie_w = (0, 0, kOmegaIe) in ECEF, 0 in flat,
// with w_ib_b the raw gyro rate (rad/s) of the IMU row at the fix time.
//
// Residual (3), prediction minus measurement, whitened, in NED at the antenna:
//   r = W C_nw (AntennaVelocity(v_w, R_wb, w_eb_b, l_b) - C_wn z_v),
// with C_nw = C_ne at the given antenna position (fixed, e.g. from the position fix: a 1 km error
// in it turns the residual by 1.6e-4 rad) or I in flat; W = diag(1/sigma), or L^-1 of a full
// covariance R = L L^T (the *FromCovariance creators). The negative of the filter's innovation.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/factors/gnss_position_factor.h"  // GnssWorldFrame, internal whitening

namespace seanav::factors {

class GnssVelocityFactor {
 public:
  /// ECEF frame. antenna: where the fix was taken (lat, lon rad, h m), for C_ne; z_v_n: antenna
  /// velocity NED (m/s) with 1-sigma N, E, D (m/s); w_ib_b: raw gyro rate (rad/s); l_b: lever
  /// arm (m, in b).
  static ceres::CostFunction* Create(const earth::Geodetic& antenna, const Eigen::Vector3d& z_v_n,
                                     const Eigen::Vector3d& sigma_ned,
                                     const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kEcef, earth::RotationEcefFromNed(antenna.lat, antenna.lon), z_v_n,
                internal::InverseSigma(sigma_ned, "GnssVelocityFactor"), w_ib_b,
                Eigen::Vector3d(0.0, 0.0, earth::wgs84::kOmegaIe), l_b);
  }
  /// ECEF frame, with the fix's full covariance R_ned (NED, (m/s)^2;
  /// GnssFix::VelocityCovariance()).
  static ceres::CostFunction* CreateFromCovariance(const earth::Geodetic& antenna,
                                                   const Eigen::Vector3d& z_v_n,
                                                   const Eigen::Matrix3d& R_ned,
                                                   const Eigen::Vector3d& w_ib_b,
                                                   const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kEcef, earth::RotationEcefFromNed(antenna.lat, antenna.lon), z_v_n,
                internal::InverseSqrtCovariance(R_ned, "GnssVelocityFactor"), w_ib_b,
                Eigen::Vector3d(0.0, 0.0, earth::wgs84::kOmegaIe), l_b);
  }
  /// Flat-Earth frame: R_wb = C_nb, no Earth rate.
  static ceres::CostFunction* CreateFlat(const Eigen::Vector3d& z_v_n,
                                         const Eigen::Vector3d& sigma_ned,
                                         const Eigen::Vector3d& w_ib_b,
                                         const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kFlatNed, Eigen::Matrix3d::Identity(), z_v_n,
                internal::InverseSigma(sigma_ned, "GnssVelocityFactor"), w_ib_b,
                Eigen::Vector3d::Zero(), l_b);
  }
  /// Flat-Earth frame, with the fix's full covariance R_ned ((m/s)^2).
  static ceres::CostFunction* CreateFlatFromCovariance(const Eigen::Vector3d& z_v_n,
                                                       const Eigen::Matrix3d& R_ned,
                                                       const Eigen::Vector3d& w_ib_b,
                                                       const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kFlatNed, Eigen::Matrix3d::Identity(), z_v_n,
                internal::InverseSqrtCovariance(R_ned, "GnssVelocityFactor"), w_ib_b,
                Eigen::Vector3d::Zero(), l_b);
  }

  template <typename T>
  bool operator()(const T* q_wb, const T* v_w, const T* b_g, T* residual) const {
    using Vec3T = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_wb);
    const Eigen::Matrix<T, 3, 3> R_wb = q.toRotationMatrix();
    const Vec3T w_eb_b =
        (w_ib_b_.cast<T>() - Eigen::Map<const Vec3T>(b_g)) - R_wb.transpose() * w_ie_w_.cast<T>();
    const Vec3T v_ant = AntennaVelocity<T>(Vec3T(Eigen::Map<const Vec3T>(v_w)), R_wb, w_eb_b, l_b_);
    Eigen::Map<Vec3T> res(residual);
    res = W_.cast<T>() * (v_ant - z_w_.cast<T>());
    return true;
  }

  GnssWorldFrame frame() const { return frame_; }

 private:
  GnssVelocityFactor(GnssWorldFrame frame, const Eigen::Vector3d& z_w, const Eigen::Matrix3d& W,
                     const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& w_ie_w,
                     const Eigen::Vector3d& l_b)
      : frame_(frame), z_w_(z_w), W_(W), w_ib_b_(w_ib_b), w_ie_w_(w_ie_w), l_b_(l_b) {}

  static ceres::CostFunction* Make(GnssWorldFrame frame, const Eigen::Matrix3d& C_wn,
                                   const Eigen::Vector3d& z_v_n, const Eigen::Matrix3d& W_ned,
                                   const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& w_ie_w,
                                   const Eigen::Vector3d& l_b) {
    const Eigen::Matrix3d W = W_ned * C_wn.transpose();
    return new ceres::AutoDiffCostFunction<GnssVelocityFactor, 3, 4, 3, 3>(
        new GnssVelocityFactor(frame, C_wn * z_v_n, W, w_ib_b, w_ie_w, l_b));
  }

  GnssWorldFrame frame_;
  Eigen::Vector3d z_w_;     ///< C_wn z_v (m/s, in w)
  Eigen::Matrix3d W_;       ///< W C_nw (s/m)
  Eigen::Vector3d w_ib_b_;  ///< raw gyro rate (rad/s)
  Eigen::Vector3d w_ie_w_;  ///< Earth rate in w (rad/s)
  Eigen::Vector3d l_b_;     ///< lever arm (m, in b)
};

}  // namespace seanav::factors
