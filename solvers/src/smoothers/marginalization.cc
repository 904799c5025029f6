#include "marginalization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "chain.h"

namespace seanav::smoothers {
namespace {

// The prior's square root from the marginal information Hm and gradient gm (n x n, n): an
// eigen-decomposition of the diagonally scaled information, Hm = D Hs D, D = diag(Hm)^1/2,
// Hs = V L V^T, so J = L^1/2 V^T D and r0 = L^-1/2 V^T D^-1 gm; directions below 1e-12 of the
// largest eigenvalue dropped. Fixed-size (15) or dynamic.
template <class Matrix, class Vector>
MarginalPrior SquareRoot(const Matrix& Hm, const Vector& gm) {
  const int n = static_cast<int>(Hm.rows());
  const Vector dm = Hm.diagonal().cwiseMax(1e-300).cwiseSqrt();
  const Matrix Hs = dm.cwiseInverse().asDiagonal() * Hm * dm.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(Hs);
  const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  int kept = 0;
  for (int i = 0; i < n; ++i) kept += eig.eigenvalues()(i) > floor;
  MarginalPrior out;
  out.J.resize(kept, n);
  out.r0.resize(kept);
  const Vector gs = gm.cwiseQuotient(dm);
  for (int i = 0, row = 0; i < n; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (!(lambda > floor)) continue;
    out.J.row(row) = std::sqrt(lambda) * eig.eigenvectors().col(i).transpose() * dm.asDiagonal();
    out.r0(row) = eig.eigenvectors().col(i).dot(gs) / std::sqrt(lambda);
    ++row;
  }
  return out;
}

}  // namespace

MarginalPrior MarginalizeFirst(const PairInformation& H, const PairGradient& g) {
  constexpr int N = kErrorStateDim;
  const Matrix15d H00inv = InverseSpd(H.topLeftCorner<N, N>(), "marginalization");
  const Matrix15d H10 = H.bottomLeftCorner<N, N>();
  Matrix15d Hm = H.bottomRightCorner<N, N>() - H10 * H00inv * H10.transpose();
  Hm = 0.5 * (Hm + Hm.transpose());
  const Vector15d gm = g.tail<N>() - H10 * H00inv * g.head<N>();
  return SquareRoot(Hm, gm);
}

MarginalPrior MarginalizeFirst(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n0) {
  const int n = static_cast<int>(H.rows()) - n0;
  if (n0 <= 0 || n <= 0 || H.cols() != H.rows() || g.size() != H.rows())
    throw std::logic_error("MarginalizeFirst: H must be square, g of its size, 0 < n0 < size");
  const Eigen::MatrixXd H00inv = InverseSpdX(H.topLeftCorner(n0, n0), "marginalization");
  const Eigen::MatrixXd H10 = H.bottomLeftCorner(n, n0);
  Eigen::MatrixXd Hm = H.bottomRightCorner(n, n) - H10 * H00inv * H10.transpose();
  Hm = 0.5 * (Hm + Hm.transpose());
  const Eigen::VectorXd gm = g.tail(n) - H10 * (H00inv * g.head(n0));
  return SquareRoot(Hm, gm);
}

}  // namespace seanav::smoothers
