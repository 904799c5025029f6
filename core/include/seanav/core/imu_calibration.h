// The IMU's calibration terms as an estimator models them (docs/conventions.md, "Calibration
// blocks"): one sensor model, in core, for every estimator that estimates them.
//
//   f_meas = D_a (M_a f + b_a) + n_a          D = I + diag(dK), M = I + N (N off-diagonal)
//   w_meas = D_g (M_g w + S_g f + b_g) + n_g
//
// the paper's f = (1 + dK)(f + N f + b + v), w = (1 + dK)(w + S f + b + v) with cross-axis terms
// on the gyros too (docs/sensors.md), f and w the true specific force and rate in the body frame.
// The white noise is taken outside the scale factor: (1 + dK) v differs from v by dK v, 1% of
// the noise at most. The correction is the model's exact inverse:
//
//   f_c = M_a^-1 (D_a^-1 f_meas - b_a),   w_c = M_g^-1 (D_g^-1 w_meas - b_g - S_g f_c)
//
// applied to a row's increments (dv = f dt, dtheta = w dt: the terms are constant over a row).
// With every term zero it is f_meas - b_a and w_meas - b_g, bit for bit.
//
// To first order in the errors (true minus estimate) of the biases and the terms, the true
// increments differ from the corrected ones by (u = D_a^-1 dv, r = D_g^-1 dtheta, estimates
// throughout):
//
//   d(dv)     = -M_a^-1 (dN_a dv_c + D_a^-1 diag(u) dK_a + db_a dt)
//   d(dtheta) = -M_g^-1 (dN_g dtheta_c + D_g^-1 diag(r) dK_g + db_g dt + dS_g dv_c + S_g d(dv))
//
// (from (D + dD)^-1 = D^-1 - D^-1 dD D^-1 + O(dD^2), the same for M). CorrectionJacobian gives
// these as columns over a StateLayout; tests/core/imu_calibration_test.cc checks them by central
// differences of CorrectIncrement.
#pragma once

#include <Eigen/Core>

#include "seanav/core/state.h"
#include "seanav/core/state_layout.h"

namespace seanav {

struct ImuCalibration {
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();   ///< dK_g per axis (1)
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();  ///< dK_a per axis (1)
  /// N_g and N_a (rad): the diagonal is zero.
  Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d gyro_g_sensitivity = Eigen::Matrix3d::Zero();  ///< S_g, (rad/s)/(m/s^2)
};

/// The IMU blocks a layout names (gyro_scale, accel_scale, gyro_misalignment,
/// accel_misalignment, gyro_g_sensitivity).
bool HasImuCalibration(const StateLayout& layout);

/// The IMU terms from the calibration part of a state (its elements from layout offset 15 on,
/// `calibration.size() == layout.dim() - 15`, in layout order); a term the layout does not name
/// is zero. Throws std::invalid_argument for a vector of the wrong size.
ImuCalibration ImuCalibrationFrom(const StateLayout& layout, const Eigen::VectorXd& calibration);

/// The corrected increments of a row of dt s (the file comment):
/// dv_c = M_a^-1 (D_a^-1 dv - b_a dt), dtheta_c = M_g^-1 (D_g^-1 dtheta - b_g dt - S_g dv_c).
void CorrectImuIncrement(const ImuCalibration& c, const ImuBias& bias, double dt,
                         const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dv,
                         Eigen::Vector3d* dtheta_c, Eigen::Vector3d* dv_c);

/// d[dtheta_c; dv_c] / d(state error): 6 rows (the true minus the corrected increments, rad and
/// m/s, in the body frame), layout.dim() columns, non-zero only in the bias columns and the IMU
/// calibration blocks' (the file comment's first-order terms). dtheta, dv: the raw increments;
/// dtheta_c, dv_c: CorrectImuIncrement's.
Eigen::Matrix<double, 6, Eigen::Dynamic> ImuCorrectionJacobian(
    const StateLayout& layout, const ImuCalibration& c, double dt, const Eigen::Vector3d& dtheta,
    const Eigen::Vector3d& dv, const Eigen::Vector3d& dtheta_c, const Eigen::Vector3d& dv_c);

}  // namespace seanav
