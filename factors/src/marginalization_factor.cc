#include "seanav/factors/marginalization_factor.h"

#include <stdexcept>

#include "seanav/core/so3.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {

namespace {

int AmbientSize(const MarginalizationFactor::Block& b) { return static_cast<int>(b.x_lin.size()); }
int TangentSize(const MarginalizationFactor::Block& b) {
  return b.manifold ? b.manifold->TangentSize() : AmbientSize(b);
}

}  // namespace

MarginalizationFactor* MarginalizationFactor::Create(std::vector<Block> blocks,
                                                     const Eigen::VectorXd& r0,
                                                     const Eigen::MatrixXd& J) {
  int tangent = 0;
  for (const Block& b : blocks) {
    if (b.x_lin.empty() || (b.manifold && b.manifold->AmbientSize() != AmbientSize(b))) {
      throw std::invalid_argument(
          "MarginalizationFactor::Create: empty block or manifold size mismatch");
    }
    tangent += TangentSize(b);
  }
  if (blocks.empty() || r0.size() == 0 || J.rows() != r0.size() || J.cols() != tangent) {
    throw std::invalid_argument(
        "MarginalizationFactor::Create: J must be r0.size() x (sum of tangent sizes)");
  }
  return new MarginalizationFactor(std::move(blocks), r0, J);
}

MarginalizationFactor::MarginalizationFactor(std::vector<Block> blocks, const Eigen::VectorXd& r0,
                                             const Eigen::MatrixXd& J)
    : blocks_(std::move(blocks)), r0_(r0), J_(J) {
  set_num_residuals(static_cast<int>(r0_.size()));
  int off = 0;
  for (const Block& b : blocks_) {
    mutable_parameter_block_sizes()->push_back(AmbientSize(b));
    tangent_offset_.push_back(off);
    off += TangentSize(b);
  }
}

bool MarginalizationFactor::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const int m = static_cast<int>(r0_.size());
  Eigen::VectorXd dx(J_.cols());
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const Block& b = blocks_[k];
    const int n = TangentSize(b);
    if (b.manifold) {
      if (!b.manifold->Minus(parameters[k], b.x_lin.data(), dx.data() + tangent_offset_[k]))
        return false;
    } else {
      for (int i = 0; i < n; ++i) dx(tangent_offset_[k] + i) = parameters[k][i] - b.x_lin[i];
    }
  }
  Eigen::Map<Eigen::VectorXd> res(residuals, m);
  res = r0_ + J_ * dx;
  if (!jacobians) return true;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    if (!jacobians[k]) continue;
    const Block& b = blocks_[k];
    const int n = TangentSize(b), na = AmbientSize(b);
    using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<RowMat> out(jacobians[k], m, na);
    const auto Jk = J_.middleCols(tangent_offset_[k], n);
    if (!b.manifold) {
      out = Jk;
      continue;
    }
    // D = d Minus(Plus(x, d), x_lin) / dd at d = 0 (tangent to tangent).
    Eigen::MatrixXd D(n, n);
    if (dynamic_cast<const RightQuaternionManifold*>(b.manifold)) {
      D = so3::RightJacobianInverse(Eigen::Vector3d(dx.segment<3>(tangent_offset_[k])));
    } else {
      const double h = 1e-6;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n), xp(na), xm(na), mp(n), mm(n);
      for (int i = 0; i < n; ++i) {
        d.setZero();
        d(i) = h;
        if (!b.manifold->Plus(parameters[k], d.data(), xp.data())) return false;
        d(i) = -h;
        if (!b.manifold->Plus(parameters[k], d.data(), xm.data())) return false;
        if (!b.manifold->Minus(xp.data(), b.x_lin.data(), mp.data())) return false;
        if (!b.manifold->Minus(xm.data(), b.x_lin.data(), mm.data())) return false;
        D.col(i) = (mp - mm) / (2.0 * h);
      }
    }
    RowMat M(n, na);
    if (!b.manifold->MinusJacobian(parameters[k], M.data())) return false;
    out = Jk * D * M;
  }
  return true;
}

}  // namespace seanav::factors
