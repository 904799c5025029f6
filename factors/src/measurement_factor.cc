#include "seanav/factors/measurement_factor.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>

#include "seanav/factors/so3_manifold.h"
#include "state_blocks.h"

namespace seanav::factors {

MeasurementFactor* MeasurementFactor::Create(const MeasurementModel* model, const Measurement& m,
                                             const MeasurementContext& context) {
  if (!model) throw std::invalid_argument("MeasurementFactor: no model");
  const int n = model->dim();
  if (m.z.size() != n || m.R.rows() != n || m.R.cols() != n)
    throw std::invalid_argument("MeasurementFactor: a " + model->kind() +
                                " measurement needs z of " + std::to_string(n) + " and R of " +
                                std::to_string(n) + "x" + std::to_string(n));
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (m.R + m.R.transpose()));
  if (llt.info() != Eigen::Success || !m.R.allFinite())
    throw std::invalid_argument("MeasurementFactor: the " + model->kind() +
                                " covariance R is not positive definite");
  const Eigen::MatrixXd L = llt.matrixL();
  const Eigen::MatrixXd W = L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  return new MeasurementFactor(model, m, context, W);
}

MeasurementFactor::MeasurementFactor(const MeasurementModel* model, const Measurement& m,
                                     const MeasurementContext& context, const Eigen::MatrixXd& W)
    : model_(model), z_(m.z), context_(context), W_(W) {
  set_num_residuals(model->dim());
  *mutable_parameter_block_sizes() = {3, 4, 3, 3, 3};
}

bool MeasurementFactor::Evaluate(double const* const* p, double* residuals,
                                 double** jacobians) const {
  return EvaluateAt(context_, p, residuals, jacobians);
}

bool MeasurementFactor::EvaluateAt(const MeasurementContext& context, double const* const* p,
                                   double* residuals, double** jacobians) const {
  const ImuState s = internal::StateFromBlocks(p);
  const int n = model_->dim();
  Eigen::MatrixXd H;
  const Eigen::VectorXd y = model_->Innovation(s, context, z_, jacobians ? &H : nullptr);
  Eigen::Map<Eigen::VectorXd>(residuals, n) = -(W_ * y);
  if (!jacobians) return true;
  WriteStateJacobians(W_ * H, p, jacobians);  // dr/dd, n x 15, tangent order
  return true;
}

void MeasurementFactor::WriteStateJacobians(const Eigen::MatrixXd& J, double const* const* p,
                                            double** jacobians) {
  const int n = static_cast<int>(J.rows());
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto put = [&](int block, int col, int size) {
    if (jacobians[block]) Eigen::Map<RowMajor>(jacobians[block], n, size) = J.middleCols(col, size);
  };
  put(0, tangent::kPos, 3);
  put(2, tangent::kVel, 3);
  put(3, tangent::kBg, 3);
  put(4, tangent::kBa, 3);
  if (jacobians[1]) {
    double minus[12];
    RightQuaternionManifold().MinusJacobian(p[1], minus);
    const Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> M(minus);
    Eigen::Map<RowMajor>(jacobians[1], n, 4) = J.middleCols(tangent::kAtt, 3) * M;
  }
}

}  // namespace seanav::factors
