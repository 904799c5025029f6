// A Gaussian prior on a full smoother state: 15 residuals
// S [r_e - r0 (m), Log(q0^-1 q_eb) (rad, body side), v_e - v0 (m/s), b_g - b_g0, b_a - b_a0],
// with S^T S = covariance^-1 and the covariance given in that tangent order (the order of the
// IMU factor's state tangent). Parameter blocks as the ImuFactor's state: r_e (3), q_eb (4,
// RightQuaternionManifold), v_e (3), b_g (3), b_a (3). Analytic Jacobians.
#pragma once

#include <ceres/sized_cost_function.h>

#include "seanav/core/preintegration.h"

namespace seanav::factors {

class PriorFactor final : public ceres::SizedCostFunction<15, 3, 4, 3, 3, 3> {
 public:
  /// Throws std::invalid_argument if the covariance is not symmetric positive definite.
  static PriorFactor* Create(const ImuState& prior, const Matrix15d& covariance);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const ImuState& prior() const { return prior_; }
  const Matrix15d& sqrt_information() const { return sqrt_info_; }

 private:
  PriorFactor(const ImuState& prior, const Matrix15d& sqrt_info)
      : prior_(prior), sqrt_info_(sqrt_info) {}
  ImuState prior_;
  Matrix15d sqrt_info_;
};

}  // namespace seanav::factors
