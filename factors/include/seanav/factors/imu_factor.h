// The IMU factor between two smoother states (docs/preintegration.md): 15 residuals
// [rotation (rad), velocity (m/s), position (m), b_g change (rad/s), b_a change (m/s^2)],
// whitened by the square-root information of the preintegrated covariance and the bias random
// walks, with analytic Jacobians. The maths is core's ImuResidual; this is the Ceres adapter.
//
// Parameter blocks, per state (i then j), ten in all:
//   r_e (3, m, ECEF), q_eb (4, Eigen order x y z w, RightQuaternionManifold), v_e (3, m/s),
//   b_g (3, rad/s), b_a (3, m/s^2).
// Separate blocks let a solver fix or prior the biases or the attitude alone and let the
// marginalization keep only the blocks it needs; the cost is ten pointers per factor.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include "seanav/core/preintegration.h"

namespace seanav::factors {

class ImuFactor final : public ceres::SizedCostFunction<15, 3, 4, 3, 3, 3, 3, 4, 3, 3, 3> {
 public:
  /// Copies the preintegrated measurement. The residual is first order in the bias change from
  /// the preintegration's linearization point (smooth, as a solver needs); call Relinearize
  /// between solves when the bias estimate has moved far. Throws std::invalid_argument if the
  /// residual covariance is not positive definite (a zero noise density, or no increments).
  static ImuFactor* Create(const Preintegrator& pim);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// Re-integrates the stored increments at a new bias linearization point. The whitening is
  /// kept, so the cost stays comparable across relinearizations. Not thread-safe against a
  /// running solve.
  void Relinearize(const ImuBias& bias) { pim_.Relinearize(bias); }

  const Preintegrator& preintegrator() const { return pim_; }
  /// S with S^T S = covariance^-1 (lower triangular).
  const Matrix15d& sqrt_information() const { return sqrt_info_; }

 private:
  explicit ImuFactor(const Preintegrator& pim);
  Preintegrator pim_;
  Matrix15d sqrt_info_;
};

/// The IMU factor with calibration states (PreintegrationOptions::calibration): the ten blocks
/// of ImuFactor, then one block of the calibration elements (pim.calibration_size(), in state
/// order; the smoothers' static or window-wide calibration), which the residual is first order
/// in from the preintegration's linearization point, as in the biases. Analytic Jacobians
/// (ImuResidual's).
class ImuCalibrationFactor final : public ceres::CostFunction {
 public:
  /// Throws std::invalid_argument as ImuFactor::Create does, or if the preintegration has no
  /// calibration elements.
  static ImuCalibrationFactor* Create(const Preintegrator& pim);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// Re-integrates at a new bias and calibration linearization point (the whitening is kept).
  void Relinearize(const ImuBias& bias, const Eigen::VectorXd& calibration) {
    pim_.Relinearize(bias, calibration);
  }
  const Preintegrator& preintegrator() const { return pim_; }

 private:
  explicit ImuCalibrationFactor(const Preintegrator& pim);
  Preintegrator pim_;
  Matrix15d sqrt_info_;
};

}  // namespace seanav::factors
