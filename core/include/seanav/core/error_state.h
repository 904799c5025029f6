// The three 15-element orders of seanav, fixed once (docs/conventions.md, "Error states" and
// "State algebra"). Code indexes them by these names, never by bare numbers; core/state.h maps
// between the first two.
#pragma once

#include <Eigen/Core>

namespace seanav {

inline constexpr int kErrorStateDim = 15;

// The filter's error state, true minus estimate, at a NominalState: [dp_n, dv_n, phi_n, db_g,
// db_a]. Every estimator's output covariance (EstimateEpoch::P) is in this order.
inline constexpr int kPos = 0;  ///< dp_n, m north, east, down, in the tangent plane at the estimate
inline constexpr int kVel = 3;  ///< dv_n, m/s
inline constexpr int kAtt = 6;  ///< phi_n, rad (C_nb = Exp(phi_n) C_nb_est)
inline constexpr int kBg = 9;   ///< gyro bias error, rad/s
inline constexpr int kBa = 12;  ///< accel bias error, m/s^2

/// The smoother's tangent at an ImuState (the Ceres blocks' tangents, PriorFactor, the IMU
/// residual's Jacobian columns): [dp_w, dtheta_b, dv_w, db_g, db_a], w the world frame (ECEF,
/// or the flat NED plane), the attitude perturbed on the right (body side).
namespace tangent {
inline constexpr int kPos = 0;  ///< dp_w, m
inline constexpr int kAtt = 3;  ///< dtheta_b, rad: R_wb = R_wb_est Exp(dtheta_b)
inline constexpr int kVel = 6;  ///< dv_w, m/s
inline constexpr int kBg = 9;   ///< rad/s
inline constexpr int kBa = 12;  ///< m/s^2
}  // namespace tangent

/// The rows of the IMU residual (core/preintegration.h, ImuResidual): [rotation, velocity,
/// position, b_g change, b_a change]; the rotation in b(j) (a body-side tangent at the second
/// state), velocity and position in b(i). A residual, not a state: nothing maps onto it.
namespace imu_residual {
inline constexpr int kRot = 0;  ///< rad
inline constexpr int kVel = 3;  ///< m/s
inline constexpr int kPos = 6;  ///< m
inline constexpr int kBg = 9;   ///< rad/s
inline constexpr int kBa = 12;  ///< m/s^2
}  // namespace imu_residual

using Matrix15d = Eigen::Matrix<double, kErrorStateDim, kErrorStateDim>;
using Vector15d = Eigen::Matrix<double, kErrorStateDim, 1>;
/// A covariance in the filter's error-state order.
using ErrorCovariance = Matrix15d;

}  // namespace seanav
