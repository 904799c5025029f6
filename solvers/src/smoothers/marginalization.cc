#include "marginalization.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "chain.h"

namespace seanav::smoothers {

MarginalPrior MarginalizeFirst(const PairInformation& H, const PairGradient& g) {
  constexpr int N = kErrorStateDim;
  const Matrix15d H00inv = InverseSpd(H.topLeftCorner<N, N>(), "marginalization");
  const Matrix15d H10 = H.bottomLeftCorner<N, N>();
  Matrix15d Hm = H.bottomRightCorner<N, N>() - H10 * H00inv * H10.transpose();
  Hm = 0.5 * (Hm + Hm.transpose());
  const Vector15d gm = g.tail<N>() - H10 * H00inv * g.head<N>();
  // Square root by eigen-decomposition of the diagonally scaled information: Hm = D Hs D,
  // D = diag(Hm)^1/2, Hs = V L V^T, so J = L^1/2 V^T D and r0 = L^-1/2 V^T D^-1 gm.
  const Vector15d dm = Hm.diagonal().cwiseMax(1e-300).cwiseSqrt();
  const Matrix15d Hs = dm.cwiseInverse().asDiagonal() * Hm * dm.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix15d> eig(Hs);
  const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  int kept = 0;
  for (int i = 0; i < N; ++i) kept += eig.eigenvalues()(i) > floor;
  MarginalPrior out;
  out.J.resize(kept, N);
  out.r0.resize(kept);
  const Vector15d gs = gm.cwiseQuotient(dm);
  for (int i = 0, row = 0; i < N; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (!(lambda > floor)) continue;
    out.J.row(row) = std::sqrt(lambda) * eig.eigenvectors().col(i).transpose() * dm.asDiagonal();
    out.r0(row) = eig.eigenvectors().col(i).dot(gs) / std::sqrt(lambda);
    ++row;
  }
  return out;
}

}  // namespace seanav::smoothers
