// First-estimate Jacobians (Huang, Mourikis and Roumeliotis 2010, "Observability-based rules for
// designing consistent EKF SLAM estimators"; Leutenegger et al. 2015 for the sliding window): a
// cost function whose residual and Jacobians are an inner cost function's at the current values,
// except the Jacobians with respect to its first blocks, which are taken at fixed values x_lin
// (their linearization point in a marginalization prior), so that the prior and the factor agree
// on what is observable.
//
// For a block on a manifold M the ambient Jacobian returned is
//   J_amb(x_lin) PlusJacobian(x_lin) MinusJacobian(x)
// (the tangent Jacobian at x_lin times M's MinusJacobian at the current value x), so that
// Ceres' product with PlusJacobian(x) gives the tangent Jacobian at x_lin back (exactly where
// MinusJacobian(x) PlusJacobian(x) = I, as for RightQuaternionManifold).
#pragma once

#include <ceres/cost_function.h>
#include <ceres/manifold.h>

#include <vector>

namespace seanav::factors {

class FirstEstimateCost final : public ceres::CostFunction {
 public:
  struct Block {
    std::vector<double> x_lin;                  ///< linearization point, ambient size
    const ceres::Manifold* manifold = nullptr;  ///< not owned; nullptr = Euclidean
  };

  /// Holds the Jacobians of inner's first held.size() parameter blocks at their x_lin. `inner`
  /// is not owned and must outlive this. Throws std::invalid_argument if there are more held
  /// blocks than inner has, or a block's x_lin or manifold does not match its size.
  FirstEstimateCost(const ceres::CostFunction* inner, std::vector<Block> held);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const ceres::CostFunction* inner_;
  std::vector<Block> held_;
};

}  // namespace seanav::factors
