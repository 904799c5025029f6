// The RTS backward pass on a linear-Gaussian chain against the textbook RTS smoother written
// here and the exact batch solution (the information-form least squares over all states).
#include "seanav/solvers/rts.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "seanav/sim/random.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using namespace seanav::sim;

constexpr int N = 4;
using Vec = Eigen::Matrix<double, N, 1>;
using Mat = Eigen::Matrix<double, N, N>;

struct Chain {
  Mat A, Q, P0;
  Eigen::Matrix<double, 2, N> H;
  Eigen::Matrix2d R;
  Vec x0;
  std::vector<Eigen::Vector2d> z;  // z[k] at state k (k >= 1)
};

Chain MakeChain(int n) {
  Chain c;
  const double dt = 1.0;
  c.A.setIdentity();
  c.A(0, 2) = c.A(1, 3) = dt;  // 2-D constant velocity
  c.A(2, 3) = 0.05;            // a little coupling so the chain is not separable
  c.Q = Mat::Identity() * 0.01;
  c.Q(0, 0) = c.Q(1, 1) = 0.002;
  c.P0 = Mat::Identity() * 4.0;
  c.H.setZero();
  c.H(0, 0) = c.H(1, 1) = 1.0;
  c.R = Eigen::Matrix2d::Identity() * 2.25;
  c.x0 = Vec(1.0, -2.0, 0.5, 0.3);
  Rng rng(123);
  Vec x = c.x0 + Eigen::LLT<Mat>(c.P0).matrixL() *
                     Vec(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
  c.z.resize(static_cast<std::size_t>(n));
  const Mat Lq = Eigen::LLT<Mat>(c.Q).matrixL();
  for (int k = 1; k < n; ++k) {
    x = c.A * x + Lq * Vec(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
    c.z[static_cast<std::size_t>(k)] = c.H * x + 1.5 * Eigen::Vector2d(rng.Normal(), rng.Normal());
  }
  return c;
}

TEST(Rts, LinearChainEqualsTextbookRtsAndTheBatchSolution) {
  const int n = 60;
  const Chain c = MakeChain(n);
  // Kalman filter (textbook), storing what RtsSmooth needs.
  std::vector<RtsEpoch<Vec, N>> e(static_cast<std::size_t>(n));
  e[0].predicted = e[0].updated = c.x0;
  e[0].P_predicted = e[0].P_updated = c.P0;
  e[0].Phi.setIdentity();
  for (int k = 1; k < n; ++k) {
    auto& ek = e[static_cast<std::size_t>(k)];
    const auto& ep = e[static_cast<std::size_t>(k - 1)];
    ek.Phi = c.A;
    ek.predicted = c.A * ep.updated;
    ek.P_predicted = c.A * ep.P_updated * c.A.transpose() + c.Q;
    const Eigen::Matrix2d S = c.H * ek.P_predicted * c.H.transpose() + c.R;
    const Eigen::Matrix<double, N, 2> K = ek.P_predicted * c.H.transpose() * S.inverse();
    ek.updated = ek.predicted + K * (c.z[static_cast<std::size_t>(k)] - c.H * ek.predicted);
    ek.P_updated = (Mat::Identity() - K * c.H) * ek.P_predicted;
  }
  std::vector<Vec> xs;
  std::vector<Mat> Ps;
  RtsSmooth<Vec, N>(
      e, [](const Vec& a, const Vec& b) -> Vec { return a - b; },
      [](const Vec& x, const Vec& d) -> Vec { return x + d; }, &xs, &Ps);

  // Textbook RTS (Rauch, Tung, Striebel 1965), written out with its own gain.
  std::vector<Vec> xt(static_cast<std::size_t>(n));
  std::vector<Mat> Pt(static_cast<std::size_t>(n));
  xt.back() = e.back().updated;
  Pt.back() = e.back().P_updated;
  for (int k = n - 2; k >= 0; --k) {
    const auto uk = static_cast<std::size_t>(k);
    const Mat G = e[uk].P_updated * c.A.transpose() * e[uk + 1].P_predicted.inverse();
    xt[uk] = e[uk].updated + G * (xt[uk + 1] - e[uk + 1].predicted);
    Pt[uk] = e[uk].P_updated + G * (Pt[uk + 1] - e[uk + 1].P_predicted) * G.transpose();
  }

  // Batch: minimize |x0 - m0|^2_P0 + sum |x_k - A x_{k-1}|^2_Q + sum |z_k - H x_k|^2_R.
  const int D = N * n;
  Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(D, D);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(D);
  const Mat P0i = c.P0.inverse(), Qi = c.Q.inverse();
  const Eigen::Matrix2d Ri = c.R.inverse();
  Lambda.block<N, N>(0, 0) += P0i;
  eta.segment<N>(0) += P0i * c.x0;
  for (int k = 1; k < n; ++k) {
    const int i = N * (k - 1), j = N * k;
    Lambda.block<N, N>(i, i) += c.A.transpose() * Qi * c.A;
    Lambda.block<N, N>(i, j) -= c.A.transpose() * Qi;
    Lambda.block<N, N>(j, i) -= Qi * c.A;
    Lambda.block<N, N>(j, j) += Qi + c.H.transpose() * Ri * c.H;
    eta.segment<N>(j) += c.H.transpose() * Ri * c.z[static_cast<std::size_t>(k)];
  }
  const Eigen::VectorXd xb = Lambda.ldlt().solve(eta);
  const Eigen::MatrixXd Pb = Lambda.inverse();

  double dx_t = 0, dP_t = 0, dx_b = 0, dP_b = 0;
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    dx_t = std::max(dx_t, (xs[uk] - xt[uk]).cwiseAbs().maxCoeff());
    dP_t = std::max(dP_t, (Ps[uk] - Pt[uk]).cwiseAbs().maxCoeff());
    dx_b = std::max(dx_b, (xs[uk] - xb.segment<N>(N * k)).cwiseAbs().maxCoeff());
    dP_b = std::max(dP_b, (Ps[uk] - Pb.block<N, N>(N * k, N * k)).cwiseAbs().maxCoeff());
  }
  std::printf(
      "[figure] linear chain, 60 epochs: |rts - textbook| %.1e (x) %.1e (P); |rts - batch| %.1e "
      "(x) %.1e (P)\n",
      dx_t, dP_t, dx_b, dP_b);
  EXPECT_LT(dx_t, 1e-9);
  EXPECT_LT(dP_t, 1e-9);
  EXPECT_LT(dx_b, 1e-9);
  EXPECT_LT(dP_b, 1e-9);
  // And smoothing did something: the first state moved from its filtered value.
  EXPECT_GT((xs[0] - e[0].updated).norm(), 0.1);
}

}  // namespace
}  // namespace seanav
