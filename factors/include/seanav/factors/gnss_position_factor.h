// The GNSS position factor (docs/preintegration.md): one antenna position fix against one
// smoother state, autodiffed through core's AntennaPosition, so the filter's
// LinearizeGnssPosition and this factor evaluate the same h(x) (docs/estimators.md).
//
// Parameter blocks: r_w (3, m) and q_wb (4, Eigen order x y z w, RightQuaternionManifold).
// World frame w (GnssWorldFrame): ECEF, where the blocks are the smoother's r_e and q_eb, or the
// flat NED plane, where they are p_n (m from the plane's origin) and q_nb.
//
// Residual (3), prediction minus measurement, whitened, in NED at the measurement:
//   r = W C_nw(z) (AntennaPosition(r_w, R_wb(q_wb), l_b) - z_w),
// with C_nw(z) = C_ne at the fix (ECEF) or I (flat); C_nw(z) and z_w are computed once in Create.
// W whitens the NED error: diag(1/sigma) from sigmas, or L^-1 from a full covariance R = L L^T
// (Cholesky; the *FromCovariance creators), so that |r|^2 = e_n^T R^-1 e_n either way.
// Sign: this is the negative of the filter's innovation y = z - h(x) (whitened), up to the
// O(|y|^2 / R) difference of evaluating NED at the fix rather than at the predicted antenna.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"

namespace seanav::factors {

/// The world frame of a GNSS factor's state blocks.
enum class GnssWorldFrame {
  kEcef,     ///< blocks r_e, q_eb, v_e (WGS-84, rotating Earth)
  kFlatNed,  ///< blocks p_n, q_nb, v_n in the flat-Earth NED plane (no Earth rate)
};

namespace internal {
/// diag(1/sigma); throws std::invalid_argument unless every sigma is finite and > 0.
inline Eigen::Matrix3d InverseSigma(const Eigen::Vector3d& sigma, const char* who) {
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(sigma(i)) && sigma(i) > 0.0))
      throw std::invalid_argument(std::string(who) + ": sigmas must be finite and > 0");
  return sigma.cwiseInverse().asDiagonal();
}
/// L^-1 for R = L L^T (R a full NED covariance); throws std::invalid_argument unless R is finite,
/// symmetric and positive definite.
inline Eigen::Matrix3d InverseSqrtCovariance(const Eigen::Matrix3d& R, const char* who) {
  const Eigen::LLT<Eigen::Matrix3d> llt(R);
  if (!R.allFinite() || !R.isApprox(R.transpose(), 1e-12) || llt.info() != Eigen::Success)
    throw std::invalid_argument(std::string(who) +
                                ": the covariance must be finite, symmetric and positive definite");
  return llt.matrixL().solve(Eigen::Matrix3d::Identity());
}
}  // namespace internal

class GnssPositionFactor {
 public:
  /// ECEF frame, fix z = antenna (lat, lon rad, h m) with 1-sigma N, E, D (m); lever arm l_b
  /// (m, IMU to antenna in b). Caller owns the result (or hands it to a ceres::Problem).
  static ceres::CostFunction* Create(const earth::Geodetic& z, const Eigen::Vector3d& sigma_ned,
                                     const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kEcef, earth::GeodeticToEcef(z),
                earth::RotationEcefFromNed(z.lat, z.lon).transpose(),
                internal::InverseSigma(sigma_ned, "GnssPositionFactor"), l_b);
  }
  /// ECEF frame, with the fix's full covariance R_ned (NED, m^2; GnssFix::PositionCovariance()).
  static ceres::CostFunction* CreateFromCovariance(const earth::Geodetic& z,
                                                   const Eigen::Matrix3d& R_ned,
                                                   const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kEcef, earth::GeodeticToEcef(z),
                earth::RotationEcefFromNed(z.lat, z.lon).transpose(),
                internal::InverseSqrtCovariance(R_ned, "GnssPositionFactor"), l_b);
  }
  /// ECEF frame, fix z_e = antenna ECEF (m).
  static ceres::CostFunction* CreateEcef(const Eigen::Vector3d& z_e,
                                         const Eigen::Vector3d& sigma_ned,
                                         const Eigen::Vector3d& l_b) {
    return Create(earth::EcefToGeodetic(z_e), sigma_ned, l_b);
  }
  /// Flat-Earth frame, fix z_n = antenna NED in the plane (m).
  static ceres::CostFunction* CreateFlat(const Eigen::Vector3d& z_n,
                                         const Eigen::Vector3d& sigma_ned,
                                         const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kFlatNed, z_n, Eigen::Matrix3d::Identity(),
                internal::InverseSigma(sigma_ned, "GnssPositionFactor"), l_b);
  }
  /// Flat-Earth frame, with the fix's full covariance R_ned (m^2).
  static ceres::CostFunction* CreateFlatFromCovariance(const Eigen::Vector3d& z_n,
                                                       const Eigen::Matrix3d& R_ned,
                                                       const Eigen::Vector3d& l_b) {
    return Make(GnssWorldFrame::kFlatNed, z_n, Eigen::Matrix3d::Identity(),
                internal::InverseSqrtCovariance(R_ned, "GnssPositionFactor"), l_b);
  }

  template <typename T>
  bool operator()(const T* r_w, const T* q_wb, T* residual) const {
    using Vec3T = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Vec3T> p(r_w);
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_wb);
    const Eigen::Matrix<T, 3, 3> R_wb = q.toRotationMatrix();
    const Vec3T ant = AntennaPosition<T>(Vec3T(p), R_wb, l_b_);
    Eigen::Map<Vec3T> res(residual);
    res = W_.cast<T>() * (ant - z_w_.cast<T>());
    return true;
  }

  GnssWorldFrame frame() const { return frame_; }

 private:
  GnssPositionFactor(GnssWorldFrame frame, const Eigen::Vector3d& z_w, const Eigen::Matrix3d& W,
                     const Eigen::Vector3d& l_b)
      : frame_(frame), z_w_(z_w), W_(W), l_b_(l_b) {}

  static ceres::CostFunction* Make(GnssWorldFrame frame, const Eigen::Vector3d& z_w,
                                   const Eigen::Matrix3d& C_nw, const Eigen::Matrix3d& W_ned,
                                   const Eigen::Vector3d& l_b) {
    const Eigen::Matrix3d W = W_ned * C_nw;
    return new ceres::AutoDiffCostFunction<GnssPositionFactor, 3, 3, 4>(
        new GnssPositionFactor(frame, z_w, W, l_b));
  }

  GnssWorldFrame frame_;
  Eigen::Vector3d z_w_;  ///< fix in w (m)
  Eigen::Matrix3d W_;    ///< W C_nw(z) (1/m)
  Eigen::Vector3d l_b_;  ///< lever arm (m, in b)
};

}  // namespace seanav::factors
