// Rauch-Tung-Striebel smoothing of a closed-loop error-state filter (docs/estimators.md).
//
// At each epoch k the filter stored the predicted nominal state x-_k with covariance P-_k, the
// updated x+_k, P+_k, and the transition Phi_k from the updated k-1 to the predicted k. After a
// closed-loop reset the filter's error at k-1 is zero about x+_{k-1}, and the one at k is zero
// about x-_k, so the smoothed error at k+1 must be expressed about the PREDICTED state there:
//   C_k   = P+_k Phi_{k+1}^T (P-_{k+1})^-1
//   dx_k  = C_k (x^s_{k+1} [-] x-_{k+1})                 (error about x+_k)
//   x^s_k = x+_k [+] dx_k,   P^s_k = P+_k + C_k (P^s_{k+1} - P-_{k+1}) C_k^T
// (Rauch, Tung, Striebel, AIAA J. 3(8), 1965; in error-state form e.g. Groves 2013, Sec. 3.4.2).
// Using x+_{k+1} instead of x-_{k+1} would make every correction vanish: the pass would return
// the filter.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace seanav {

/// The generic backward pass over vector-space errors of dimension N. `minus(a, b)` is the
/// error a [-] b and `plus(x, dx)` the state x [+] dx, of the caller's state type X.
template <typename X, int N>
struct RtsEpoch {
  X predicted, updated;
  Eigen::Matrix<double, N, N> P_predicted, P_updated,
      Phi;  ///< Phi: from updated k-1 to predicted k
};

template <typename X, int N>
void RtsSmooth(const std::vector<RtsEpoch<X, N>>& e,
               const std::function<Eigen::Matrix<double, N, 1>(const X&, const X&)>& minus,
               const std::function<X(const X&, const Eigen::Matrix<double, N, 1>&)>& plus,
               std::vector<X>* x_s, std::vector<Eigen::Matrix<double, N, N>>* P_s) {
  using Mat = Eigen::Matrix<double, N, N>;
  const std::size_t n = e.size();
  x_s->clear();
  P_s->clear();
  if (n == 0) return;
  x_s->assign(n, e[n - 1].updated);
  P_s->assign(n, e[n - 1].P_updated);
  (*x_s)[n - 1] = e[n - 1].updated;
  (*P_s)[n - 1] = e[n - 1].P_updated;
  for (std::size_t k = n - 1; k-- > 0;) {
    const Eigen::LDLT<Mat> ldlt(e[k + 1].P_predicted);
    // C = P+_k Phi^T (P-)^-1, computed as ((P-)^-1 Phi P+_k)^T (P- and P+ symmetric).
    const Mat C = ldlt.solve(e[k + 1].Phi * e[k].P_updated).transpose();
    const Eigen::Matrix<double, N, 1> dx = C * minus((*x_s)[k + 1], e[k + 1].predicted);
    (*x_s)[k] = plus(e[k].updated, dx);
    Mat P = e[k].P_updated + C * ((*P_s)[k + 1] - e[k + 1].P_predicted) * C.transpose();
    (*P_s)[k] = 0.5 * (P + P.transpose());
  }
}

}  // namespace seanav
