// A linear prior left by marginalization: r = r0 + J [x_1 (-) x_lin,1; ...; x_n (-) x_lin,n]
// on a set of parameter blocks, with (-) each block's manifold Minus (plain difference for a
// Euclidean block) and the linearization points held inside. r0 and J are already whitened
// (square-root form: the information is J^T J), so the residual goes into the cost as is.
//
// Jacobian for block k (ambient): J_k D_k(x_k) MinusJacobian(x_k), where D_k is the derivative
// of Minus(Plus(x_k, d), x_lin,k) in d at 0: the identity for Euclidean blocks, Jr^-1(Minus(x,
// x_lin)) for our RightQuaternionManifold (exact), central differences for other manifolds.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/manifold.h>

#include <Eigen/Core>
#include <vector>

namespace seanav::factors {

class MarginalizationFactor final : public ceres::CostFunction {
 public:
  struct Block {
    std::vector<double> x_lin;                  ///< linearization point, ambient size
    const ceres::Manifold* manifold = nullptr;  ///< not owned; nullptr = Euclidean
  };

  /// J has r0.size() rows and as many columns as the blocks' tangent sizes added up. Throws
  /// std::invalid_argument on inconsistent sizes.
  static MarginalizationFactor* Create(std::vector<Block> blocks, const Eigen::VectorXd& r0,
                                       const Eigen::MatrixXd& J);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const std::vector<Block>& blocks() const { return blocks_; }

 private:
  MarginalizationFactor(std::vector<Block> blocks, const Eigen::VectorXd& r0,
                        const Eigen::MatrixXd& J);
  std::vector<Block> blocks_;
  std::vector<int> tangent_offset_;
  Eigen::VectorXd r0_;
  Eigen::MatrixXd J_;
};

}  // namespace seanav::factors
