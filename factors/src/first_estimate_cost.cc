#include "seanav/factors/first_estimate_cost.h"

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace seanav::factors {

FirstEstimateCost::FirstEstimateCost(const ceres::CostFunction* inner, std::vector<Block> held)
    : inner_(inner), held_(std::move(held)) {
  if (!inner_) throw std::invalid_argument("FirstEstimateCost: no inner cost function");
  const std::vector<int>& sizes = inner_->parameter_block_sizes();
  if (held_.size() > sizes.size())
    throw std::invalid_argument("FirstEstimateCost: " + std::to_string(held_.size()) +
                                " held blocks, but the cost function has " +
                                std::to_string(sizes.size()));
  for (std::size_t b = 0; b < held_.size(); ++b) {
    const int size = sizes[b];
    if (static_cast<int>(held_[b].x_lin.size()) != size ||
        (held_[b].manifold && held_[b].manifold->AmbientSize() != size))
      throw std::invalid_argument("FirstEstimateCost: held block " + std::to_string(b) +
                                  " does not match the cost function's block of size " +
                                  std::to_string(size));
  }
  set_num_residuals(inner_->num_residuals());
  *mutable_parameter_block_sizes() = sizes;
}

bool FirstEstimateCost::Evaluate(double const* const* p, double* r, double** jac) const {
  if (!inner_->Evaluate(p, r, jac)) return false;
  if (!jac) return true;
  const int m = num_residuals();
  const std::vector<int>& sizes = parameter_block_sizes();
  const std::size_t nb = sizes.size();
  // The inner cost at the held blocks' linearization points, the others at their values, with
  // the Jacobians of the held blocks only.
  std::vector<const double*> q(p, p + nb);
  std::vector<std::vector<double>> j0(held_.size());
  std::vector<double*> jp(nb, nullptr);
  bool any = false;
  for (std::size_t b = 0; b < held_.size(); ++b) {
    q[b] = held_[b].x_lin.data();
    if (!jac[b]) continue;
    j0[b].resize(static_cast<std::size_t>(m * sizes[b]));
    jp[b] = j0[b].data();
    any = true;
  }
  if (!any) return true;
  std::vector<double> r0(static_cast<std::size_t>(m));
  if (!inner_->Evaluate(q.data(), r0.data(), jp.data())) return false;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (std::size_t b = 0; b < held_.size(); ++b) {
    if (!jac[b]) continue;
    const ceres::Manifold* M = held_[b].manifold;
    if (!M) {
      std::copy(j0[b].begin(), j0[b].end(), jac[b]);
      continue;
    }
    const int amb = M->AmbientSize(), tan = M->TangentSize();
    if (amb == 4 && tan == 3) {
      // A quaternion: fixed-size products (faster, and rounding as window.cc's own code did
      // before this class, so its first-estimate runs are unchanged to the bit).
      using Amb = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;
      const Eigen::Map<const Amb> a(j0[b].data(), m, 4);
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
      Eigen::Matrix<double, 3, 4, Eigen::RowMajor> minus;
      if (!M->PlusJacobian(held_[b].x_lin.data(), plus.data())) return false;
      if (!M->MinusJacobian(p[b], minus.data())) return false;
      Eigen::Map<Amb>(jac[b], m, 4) = (a * plus) * minus;
      continue;
    }
    const Eigen::Map<const RowMajor> a(j0[b].data(), m, amb);
    RowMajor plus(amb, tan), minus(tan, amb);
    if (!M->PlusJacobian(held_[b].x_lin.data(), plus.data())) return false;
    if (!M->MinusJacobian(p[b], minus.data())) return false;
    Eigen::Map<RowMajor>(jac[b], m, amb) = (a * plus) * minus;
  }
  return true;
}

}  // namespace seanav::factors
