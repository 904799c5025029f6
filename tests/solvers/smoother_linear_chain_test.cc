// The smoothers on a linear-Gaussian chain, against a hand-written Kalman filter and
// Rauch-Tung-Striebel smoother (issue 12's independent check of marginalization and the
// recursions).
//
// The chain: states of the smoothers' own kind (p, q, v, b_g, b_a) one second apart, linked by a
// test-only motion factor that is linear in y = [p, v, b_g, b_a]: y_{k+1} = A y_k + w,
// w ~ N(0, Q) with Q dense; the attitude a random walk of its own, Log(q_k^-1 q_{k+1}) ~
// N(0, s^2 I). Each measurement epoch observes p and the attitude's small-angle components, with
// a gap of key states without measurements. The attitude is decoupled from y (in A, Q, the
// prior and the measurement), and its measurements are exactly zero, so every estimate keeps it
// at the identity, where its residuals are exactly linear: the whole chain is linear-Gaussian
// and the smoothers' Gauss-Newton steps are exact. So:
//  - window, online (its newest state after each epoch) = the Kalman filter x_{k|k}, P_{k|k};
//  - window, lagged (a state as it leaves, given the states up to the first more than `window`
//    after it) = the fixed-lag RTS x_{k|k+W}, P_{k|k+W}; the states left at the end = RTS over
//    all;
//  - batch = RTS over the whole chain;
//  - crlb's S, F and L = the sigmas of those three covariances (the information of a linear
//    chain does not depend on where it is evaluated).
// All to 1e-9 (states in their units, sigmas of order 0.1-1; covariances as correlations), but
// the down position to 5e-9 m: the estimates' geodetic positions are only that exact
// (StateDiff).
//
// With a static calibration block c (three elements) that the motion reads linearly,
// y_{k+1} = A y_k + G c + w, the same holds for the window with calibration against the Kalman
// filter and RTS of the augmented state [x; c] (Phi = [A G; 0 I], no process noise on c): the
// window's calibration prior, its marginalization onto [x_1; c] and its augmented recursions.
#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../../solvers/src/smoothers/chain.h"
#include "seanav/core/measurement.h"
#include "seanav/core/state.h"

namespace seanav {
namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

constexpr double kAttitudeSigma = 0.02;  // rad per step of the attitude's random walk
// The tangent indices of y = [p, v, b_g, b_a].
constexpr int kY[12] = {0, 1, 2, 6, 7, 8, 9, 10, 11, 12, 13, 14};

// r = [L^-1 (y_j - A y_i) in the tangent's p, v, b_g, b_a rows; Log(q_i^-1 q_j) / s in its
// attitude rows], Q = L L^T.
struct LinearMotionResidual {
  Matrix12d W;   // L^-1 A
  Matrix12d Li;  // L^-1

  template <typename T>
  bool operator()(const T* pi, const T* qi, const T* vi, const T* bgi, const T* bai, const T* pj,
                  const T* qj, const T* vj, const T* bgj, const T* baj, T* r) const {
    Eigen::Matrix<T, 12, 1> yi, yj;
    for (int a = 0; a < 3; ++a) {
      yi(a) = pi[a], yi(3 + a) = vi[a], yi(6 + a) = bgi[a], yi(9 + a) = bai[a];
      yj(a) = pj[a], yj(3 + a) = vj[a], yj(6 + a) = bgj[a], yj(9 + a) = baj[a];
    }
    const Eigen::Matrix<T, 12, 1> e = Li.cast<T>() * yj - W.cast<T>() * yi;
    for (int a = 0; a < 12; ++a) r[kY[a]] = e(a);
    // q_i^-1 q_j with the blocks' (x, y, z, w) order, to Ceres' (w, x, y, z).
    const Eigen::Quaternion<T> a(qi[3], qi[0], qi[1], qi[2]), b(qj[3], qj[0], qj[1], qj[2]);
    const Eigen::Quaternion<T> d = a.conjugate() * b;
    const T wxyz[4] = {d.w(), d.x(), d.y(), d.z()};
    T aa[3];
    ceres::QuaternionToAngleAxis(wxyz, aa);
    for (int k = 0; k < 3; ++k) r[tangent::kAtt + k] = aa[k] / kAttitudeSigma;
    return true;
  }
};

// A cost function that fails (returns false, as one meeting a NaN does) at its evaluation
// number `fail_at` (1-based) and works at every other.
class FailingOnce final : public ceres::CostFunction {
 public:
  FailingOnce(std::unique_ptr<ceres::CostFunction> inner, int fail_at)
      : inner_(std::move(inner)), fail_at_(fail_at) {
    set_num_residuals(inner_->num_residuals());
    *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  }
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    if (++calls_ == fail_at_) return false;
    return inner_->Evaluate(p, r, j);
  }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  int fail_at_;
  mutable int calls_ = 0;
};

// LinearMotionResidual with a calibration block c of three elements: r = L^-1 (y_j - A y_i -
// G c) in the same rows.
struct CalibratedLinearMotionResidual {
  LinearMotionResidual base;
  Eigen::Matrix<double, 12, 3> LiG;  // L^-1 G

  template <typename T>
  bool operator()(const T* pi, const T* qi, const T* vi, const T* bgi, const T* bai, const T* pj,
                  const T* qj, const T* vj, const T* bgj, const T* baj, const T* c, T* r) const {
    if (!base(pi, qi, vi, bgi, bai, pj, qj, vj, bgj, baj, r)) return false;
    const Eigen::Matrix<T, 3, 1> cv(c[0], c[1], c[2]);
    const Eigen::Matrix<T, 12, 1> e = LiG.cast<T>() * cv;
    for (int a = 0; a < 12; ++a) r[kY[a]] -= e(a);
    return true;
  }
};

class LinearMotion final : public smoothers::Motion {
 public:
  /// The factor into state `fail_state` (0: none) fails at its evaluation `fail_at`.
  int fail_state = 0, fail_at = 0;

  /// G: how the calibration (3 elements) enters the motion; empty (0 columns) for none.
  LinearMotion(const Matrix12d& A, const Matrix12d& Q,
               const Eigen::Matrix<double, 12, Eigen::Dynamic>& G =
                   Eigen::Matrix<double, 12, Eigen::Dynamic>(12, 0))
      : A_(A), G_(G) {
    const Matrix12d L = Q.llt().matrixL();
    r_.Li = L.inverse();
    r_.W = r_.Li * A;
    if (G_.cols() == 3) rc_.LiG = r_.Li * G_;
    rc_.base = r_;
  }
  int calibration_size() const override { return static_cast<int>(G_.cols()); }
  std::unique_ptr<ceres::CostFunction> CalibratedFactor(std::size_t k, const ImuState& x,
                                                        const Eigen::VectorXd& c,
                                                        ImuState* predicted) const override {
    if (G_.cols() == 0) return Motion::CalibratedFactor(k, x, c, predicted);
    if (predicted) {
      (void)Factor(k, x, predicted);
      const Vector12d add = G_ * c;
      predicted->p_w += add.segment<3>(0);
      predicted->v_w += add.segment<3>(3);
      predicted->bias.gyro += add.segment<3>(6);
      predicted->bias.accel += add.segment<3>(9);
    }
    return std::make_unique<ceres::AutoDiffCostFunction<CalibratedLinearMotionResidual, 15, 3, 4, 3,
                                                        3, 3, 3, 4, 3, 3, 3, 3>>(
        new CalibratedLinearMotionResidual(rc_));
  }
  bool RelinearizeCalibrated(ceres::CostFunction*, const ImuState&,
                             const Eigen::VectorXd&) const override {
    return false;
  }
  std::unique_ptr<ceres::CostFunction> Factor(std::size_t k, const ImuState& x,
                                              ImuState* predicted) const override {
    if (predicted) {
      Vector12d y;
      y << x.p_w, x.v_w, x.bias.gyro, x.bias.accel;
      const Vector12d yp = A_ * y;
      *predicted = x;
      predicted->p_w = yp.segment<3>(0);
      predicted->v_w = yp.segment<3>(3);
      predicted->bias.gyro = yp.segment<3>(6);
      predicted->bias.accel = yp.segment<3>(9);
    }
    auto f = std::make_unique<
        ceres::AutoDiffCostFunction<LinearMotionResidual, 15, 3, 4, 3, 3, 3, 3, 4, 3, 3, 3>>(
        new LinearMotionResidual(r_));
    if (fail_state > 0 && k + 1 == static_cast<std::size_t>(fail_state))
      return std::make_unique<FailingOnce>(std::move(f), fail_at);
    return f;
  }
  bool Relinearize(ceres::CostFunction*, const ImuState&) const override { return false; }

 private:
  Matrix12d A_;
  Eigen::Matrix<double, 12, Eigen::Dynamic> G_;
  LinearMotionResidual r_;
  CalibratedLinearMotionResidual rc_;
};

// z = [p_w; the small-angle components of R_wb] (exact at the identity: R = I + [d]x).
struct PositionAndAttitude : MeasurementFunctor<6> {
  template <typename T>
  Eigen::Matrix<T, 6, 1> Predict(const StateView<T>& x, const MeasurementContext&) const {
    Eigen::Matrix<T, 6, 1> z;
    z << x.p_w, x.R_wb(2, 1), x.R_wb(0, 2), x.R_wb(1, 0);
    return z;
  }
};

Matrix12d RandomSpd12(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 12, 24> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(*rng);
  return a * a.transpose() / 24.0;
}

Matrix15d Embed(const Matrix12d& m12, double attitude_variance) {
  Matrix15d m = Matrix15d::Zero();
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) m(kY[i], kY[j]) = m12(i, j);
  m.block<3, 3>(tangent::kAtt, tangent::kAtt) = attitude_variance * Eigen::Matrix3d::Identity();
  return m;
}

struct Chain {
  smoothers::Setup setup;
  std::vector<NominalState> truth;
  Matrix15d Phi, Qt, P0t;  // in the tangent
  Vector15d x0t;
  Eigen::Matrix<double, 6, 15> H;
  Eigen::Matrix<double, 6, 6> R;
  /// With calibration: G in the tangent's rows (15 x 3) and the true c.
  Eigen::Matrix<double, 15, Eigen::Dynamic> Gt = Eigen::Matrix<double, 15, Eigen::Dynamic>(15, 0);
  Eigen::VectorXd c_true;
};

Vector15d TangentOf(const ImuState& s) {
  // The tangent at the identity attitude and zero elsewhere (additive blocks; the attitude's
  // Log, zero here).
  return TangentBetween(s, ImuState());
}

// n states at t = 0, 1, ..., n - 1 s; measurements at every state but the first and the key
// states of a gap [gap_begin, gap_end). With `calibrated`, a static calibration block of three
// elements (named lever_arm: the test's measurement does not read a lever arm, so only the
// motion sees it) enters the motion through a random G.
Chain MakeChain(int n, int gap_begin, int gap_end, unsigned seed, bool calibrated = false) {
  Chain c;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  smoothers::Setup& s = c.setup;
  s.earth_options.flat_earth = true;  // origin at lat 0, lon 0: w is the NED plane there
  s.earth = std::make_unique<EarthModel>(s.earth_options);
  s.mechanization.earth = s.earth_options;
  const EarthModel& earth = *s.earth;

  // A = I + dt M: p from v, v from b_a and (through a dense 3x3) b_g, biases Gauss-Markov.
  Matrix12d M = Matrix12d::Zero();
  M.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  M.block<3, 3>(3, 9) = -Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(3 + i, 6 + j) = 0.5 * g(rng);
  M.block<3, 3>(6, 6) = -0.05 * Eigen::Matrix3d::Identity();
  M.block<3, 3>(9, 9) = -0.02 * Eigen::Matrix3d::Identity();
  const Matrix12d A = Matrix12d::Identity() + M;
  const Eigen::Matrix<double, 12, 1> q_sigma = (Eigen::Matrix<double, 12, 1>() << 0.05, 0.05, 0.05,
                                                0.1, 0.1, 0.1, 0.02, 0.02, 0.02, 0.03, 0.03, 0.03)
                                                   .finished();
  // Q with the sigmas above and random correlations.
  const Matrix12d C = RandomSpd12(&rng);
  const Eigen::Matrix<double, 12, 1> d =
      q_sigma.cwiseQuotient(C.diagonal().cwiseSqrt());  // sigma_i / sqrt(C_ii)
  const Matrix12d Q = d.asDiagonal() * C * d.asDiagonal();
  Eigen::Matrix<double, 12, Eigen::Dynamic> G(12, calibrated ? 3 : 0);
  for (int i = 0; i < G.size(); ++i) G.data()[i] = 0.3 * g(rng);
  s.motion = std::make_unique<LinearMotion>(A, Q, G);
  if (calibrated) {
    s.layout = StateLayout({"lever_arm"});
    s.calibration_sigma = Eigen::Vector3d(0.5, 0.8, 0.3);
    c.c_true = s.calibration_sigma.cwiseProduct(Eigen::Vector3d(g(rng), g(rng), g(rng)));
    c.Gt.setZero(15, 3);
    for (int i = 0; i < 12; ++i) c.Gt.row(kY[i]) = G.row(i);
  }
  c.Phi = Embed(A, 1.0);
  c.Phi.block<3, 3>(tangent::kAtt, tangent::kAtt) = Eigen::Matrix3d::Identity();
  c.Qt = Embed(Q, kAttitudeSigma * kAttitudeSigma);

  // The prior: a random covariance with sigmas 0.3-1 (the attitude 0.05 rad, apart).
  const Matrix12d C0 = RandomSpd12(&rng);
  Eigen::Matrix<double, 12, 1> s0;
  for (int i = 0; i < 12; ++i) s0(i) = 0.3 + 0.7 * std::abs(g(rng)) / 3.0;
  const Eigen::Matrix<double, 12, 1> d0 = s0.cwiseQuotient(C0.diagonal().cwiseSqrt());
  const Matrix12d P0y = d0.asDiagonal() * C0 * d0.asDiagonal();
  c.P0t = Embed(P0y, 0.05 * 0.05);
  ImuState x0;
  x0.p_w = Eigen::Vector3d(1.0, -2.0, 0.5);
  x0.v_w = Eigen::Vector3d(1.0, 0.5, 0.0);
  x0.bias.gyro = Eigen::Vector3d(0.1, -0.1, 0.05);
  x0.bias.accel = Eigen::Vector3d(-0.05, 0.02, 0.1);
  s.x0 = ToNominalState(earth, x0, 0);
  s.P0 = TangentCovarianceToFilter(earth, s.x0, c.P0t);
  c.x0t = TangentOf(x0);

  // The truth: y0 ~ N(x0, P0y), then the motion; the attitude stays at the identity.
  const Matrix12d L0 = P0y.llt().matrixL(), Lq = Q.llt().matrixL();
  Vector12d y, w;
  for (int i = 0; i < 12; ++i) w(i) = g(rng);
  y << x0.p_w, x0.v_w, x0.bias.gyro, x0.bias.accel;
  y += L0 * w;

  auto model = std::make_unique<AutoDiffMeasurementModel<PositionAndAttitude>>(
      "linear_test", std::vector<std::string>{"x_m", "y_m", "z_m", "ax_rad", "ay_rad", "az_rad"});
  const MeasurementModel* mp = model.get();
  s.models.push_back(std::move(model));
  c.R.setZero();
  c.R.diagonal() << 0.3 * 0.3, 0.4 * 0.4, 0.5 * 0.5, 0.01 * 0.01, 0.01 * 0.01, 0.01 * 0.01;
  c.H.setZero();
  c.H.block<3, 3>(0, tangent::kPos).setIdentity();
  c.H.block<3, 3>(3, tangent::kAtt).setIdentity();

  s.nodes.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    if (k > 0) {
      for (int i = 0; i < 12; ++i) w(i) = g(rng);
      y = A * y + Lq * w;
      if (calibrated) y += G * c.c_true;
    }
    ImuState xt;
    xt.p_w = y.segment<3>(0);
    xt.v_w = y.segment<3>(3);
    xt.bias.gyro = y.segment<3>(6);
    xt.bias.accel = y.segment<3>(9);
    const TimeNs t = SecondsToNs(static_cast<double>(k));
    c.truth.push_back(ToNominalState(earth, xt, t));
    smoothers::Node& node = s.nodes[static_cast<std::size_t>(k)];
    node.t = t;
    node.key = k >= gap_begin && k < gap_end;
    if (k == 0 || node.key) continue;
    ScheduledMeasurement m;
    m.model = mp;
    m.m.t = t;
    m.m.R = c.R;
    m.m.z = Eigen::VectorXd::Zero(6);
    for (int i = 0; i < 3; ++i) m.m.z(i) = xt.p_w(i) + std::sqrt(c.R(i, i)) * g(rng);
    node.measurements.push_back(s.meas.size());
    s.meas.push_back(m);
  }
  return c;
}

// The Kalman filter and RTS smoother of the chain, in the tangent.
struct Reference {
  std::vector<Vector15d> xf, xp;  // filtered, predicted (xp[0] unused)
  std::vector<Matrix15d> Pf, Pp;
  const Chain* c = nullptr;

  explicit Reference(const Chain& chain) : c(&chain) {
    const std::size_t n = chain.setup.nodes.size();
    xf.resize(n), xp.resize(n), Pf.resize(n), Pp.resize(n);
    xf[0] = chain.x0t;
    Pf[0] = chain.P0t;
    for (std::size_t k = 1; k < n; ++k) {
      xp[k] = chain.Phi * xf[k - 1];
      Pp[k] = chain.Phi * Pf[k - 1] * chain.Phi.transpose() + chain.Qt;
      xf[k] = xp[k];
      Pf[k] = Pp[k];
      for (std::size_t i : chain.setup.nodes[k].measurements) {
        const Eigen::Matrix<double, 6, 1> z = chain.setup.meas[i].m.z;
        const Eigen::Matrix<double, 6, 6> S = chain.H * Pf[k] * chain.H.transpose() + chain.R;
        const Eigen::Matrix<double, 15, 6> K =
            Pf[k] * chain.H.transpose() * S.llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
        xf[k] += K * (z - chain.H * xf[k]);
        const Matrix15d IKH = Matrix15d::Identity() - K * chain.H;
        Pf[k] = IKH * Pf[k] * IKH.transpose() + K * chain.R * K.transpose();  // Joseph form
      }
    }
  }

  // State k given the measurements up to state last >= k: RTS from last back to k.
  void Smoothed(std::size_t k, std::size_t last, Vector15d* x, Matrix15d* P) const {
    Vector15d xs = xf[last];
    Matrix15d Ps = Pf[last];
    for (std::size_t j = last; j-- > k;) {
      const Matrix15d G = Pf[j] * c->Phi.transpose() * Pp[j + 1].llt().solve(Matrix15d::Identity());
      xs = xf[j] + G * (xs - xp[j + 1]);
      Ps = Pf[j] + G * (Ps - Pp[j + 1]) * G.transpose();
    }
    *x = xs;
    *P = Ps;
  }
};

// The same for the augmented state [x; c] of a calibrated chain (15 + 3), c static.
struct AugmentedReference {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  std::vector<Vec> xf, xp;
  std::vector<Mat> Pf, Pp;
  Mat Phi;

  explicit AugmentedReference(const Chain& chain) {
    const int m = static_cast<int>(chain.Gt.cols()), N = kErrorStateDim + m;
    const std::size_t n = chain.setup.nodes.size();
    Phi = Mat::Identity(N, N);
    Phi.topLeftCorner<15, 15>() = chain.Phi;
    Phi.topRightCorner(15, m) = chain.Gt;
    Mat Q = Mat::Zero(N, N), P0 = Mat::Zero(N, N), H = Mat::Zero(6, N);
    Q.topLeftCorner<15, 15>() = chain.Qt;
    P0.topLeftCorner<15, 15>() = chain.P0t;
    P0.bottomRightCorner(m, m) = chain.setup.calibration_sigma.cwiseAbs2().asDiagonal();
    H.leftCols<15>() = chain.H;
    xf.resize(n), xp.resize(n), Pf.resize(n), Pp.resize(n);
    xf[0] = Vec::Zero(N);
    xf[0].head<15>() = chain.x0t;
    Pf[0] = P0;
    for (std::size_t k = 1; k < n; ++k) {
      xp[k] = Phi * xf[k - 1];
      Pp[k] = Phi * Pf[k - 1] * Phi.transpose() + Q;
      xf[k] = xp[k];
      Pf[k] = Pp[k];
      for (std::size_t i : chain.setup.nodes[k].measurements) {
        const Vec z = chain.setup.meas[i].m.z;
        const Mat S = H * Pf[k] * H.transpose() + Mat(chain.R);
        const Mat K = Pf[k] * H.transpose() * S.llt().solve(Mat::Identity(6, 6));
        xf[k] += K * (z - H * xf[k]);
        const Mat IKH = Mat::Identity(N, N) - K * H;
        Pf[k] = IKH * Pf[k] * IKH.transpose() + K * Mat(chain.R) * K.transpose();
      }
    }
  }
  void Smoothed(std::size_t k, std::size_t last, Vec* x, Mat* P) const {
    Vec xs = xf[last];
    Mat Ps = Pf[last];
    for (std::size_t j = last; j-- > k;) {
      const Mat G =
          Pf[j] * Phi.transpose() * Pp[j + 1].llt().solve(Mat::Identity(Phi.rows(), Phi.rows()));
      xs = xf[j] + G * (xs - xp[j + 1]);
      Ps = Pf[j] + G * (Ps - Pp[j + 1]) * G.transpose();
    }
    *x = xs;
    *P = Ps;
  }
};

// The largest difference of two covariances as correlations: |a_ij - b_ij| / sqrt(b_ii b_jj).
double CovarianceDifference(const Matrix15d& a, const Matrix15d& b) {
  const Vector15d s = b.diagonal().cwiseSqrt().cwiseInverse();
  return (s.asDiagonal() * (a - b) * s.asDiagonal()).cwiseAbs().maxCoeff();
}

// An estimate in the tangent, its covariance mapped back from the filter's convention.
void ToTangent(const EarthModel& earth, const EstimateEpoch& e, Vector15d* x, Matrix15d* P) {
  const NominalState n = FromEstimate(earth, e);
  *x = TangentOf(ToImuState(earth, n));
  *P = FilterCovarianceToTangent(earth, n, e.P);
}

// The largest state difference, in units of the tolerance: the down position counts at a fifth.
// Estimates carry geodetic positions, and the flat plane's conversion goes through ECEF, whose
// coordinates of 6.4e6 m hold 9.3e-10 m per unit in the last place: a round trip moves the
// height by up to a few 1e-9 m (the horizontal components, and everything else, by 1e-12).
constexpr double kTolerance = 1e-9;
constexpr double kDownTolerance = 5e-9;
// The differences: *down of the down position (m), *rest of every other component; returned in
// units of their tolerances.
struct StateDiff {
  double down = 0.0, rest = 0.0;
  void Add(const Vector15d& a, const Vector15d& b) {
    Vector15d d = (a - b).cwiseAbs();
    down = std::max(down, d(tangent::kPos + 2));
    d(tangent::kPos + 2) = 0.0;
    rest = std::max(rest, d.maxCoeff());
  }
  double InTolerances() const { return std::max(down / kDownTolerance, rest / kTolerance); }
};

std::size_t NodeAt(const Chain& c, TimeNs t) {
  for (std::size_t k = 0; k < c.setup.nodes.size(); ++k)
    if (c.setup.nodes[k].t == t) return k;
  ADD_FAILURE() << "no node at " << t;
  return 0;
}

// The first state more than `window` s after state k (or the last state): what the window has
// used when state k leaves it, 1 s apart.
std::size_t LagEnd(const Chain& c, std::size_t k, double window) {
  std::size_t last = k;
  const std::size_t n = c.setup.nodes.size();
  while (last + 1 < n && c.setup.nodes[last].t - c.setup.nodes[k].t <= SecondsToNs(window)) ++last;
  return last;
}

SmootherOptions ChainOptions(bool first_estimate_jacobians) {
  SmootherOptions o;
  o.window = 5.0;
  o.gate_probability = 0.0;  // the check's false alarms would change the problem
  o.first_estimate_jacobians = first_estimate_jacobians;
  return o;
}

class LinearChain : public ::testing::TestWithParam<bool> {};

TEST_P(LinearChain, WindowEqualsAKalmanFilterOnlineAndAFixedLagRtsLagged) {
  const Chain c = MakeChain(60, 20, 27, 11);
  const Reference ref(c);
  const SmootherOptions o = ChainOptions(GetParam());
  WindowReport rep;
  const Trajectory t = smoothers::WindowOn(c.setup, o, nullptr, &rep);
  EXPECT_EQ(rep.unusable_solves, 0);
  EXPECT_EQ(rep.max_states, 6);  // 5 s at 1 s: six states once the oldest has left
  const EarthModel& earth = *c.setup.earth;

  // Online: every measurement epoch (and the initial state), against x_{k|k}.
  ASSERT_EQ(t.online.size(), c.setup.meas.size() + 1);
  StateDiff dx;
  double dp = 0.0;
  for (const EstimateEpoch& e : t.online) {
    const std::size_t k = NodeAt(c, e.t);
    Vector15d x;
    Matrix15d P;
    ToTangent(earth, e, &x, &P);
    dx.Add(x, ref.xf[k]);
    dp = std::max(dp, CovarianceDifference(P, ref.Pf[k]));
  }
  std::printf("online vs Kalman filter: down %.2g m, the rest %.2g, covariance %.2g\n", dx.down,
              dx.rest, dp);
  EXPECT_LT(dx.InTolerances(), 1.0) << "online state against the Kalman filter";
  EXPECT_LT(dp, kTolerance) << "online covariance against the Kalman filter";

  // Lagged: each measurement epoch once, against x_{k|last(k)}.
  ASSERT_EQ(t.epochs.size(), c.setup.meas.size() + 1);
  dx = StateDiff();
  dp = 0.0;
  double moved = 0.0;  // how far the lag moved the estimates from the filter's, for scale
  for (const EstimateEpoch& e : t.epochs) {
    const std::size_t k = NodeAt(c, e.t);
    Vector15d x, xr;
    Matrix15d P, Pr;
    ToTangent(earth, e, &x, &P);
    ref.Smoothed(k, LagEnd(c, k, o.window), &xr, &Pr);
    dx.Add(x, xr);
    dp = std::max(dp, CovarianceDifference(P, Pr));
    moved = std::max(moved, (xr - ref.xf[k]).cwiseAbs().maxCoeff());
  }
  std::printf(
      "lagged vs fixed-lag RTS: down %.2g m, the rest %.2g, covariance %.2g (the lag moved "
      "the estimates by up to %.2g)\n",
      dx.down, dx.rest, dp, moved);
  EXPECT_LT(dx.InTolerances(), 1.0) << "lagged state against the fixed-lag RTS";
  EXPECT_LT(dp, kTolerance) << "lagged covariance against the fixed-lag RTS";
  EXPECT_GT(moved, 0.05) << "the lag should change the estimates: the check would be empty";
}

INSTANTIATE_TEST_SUITE_P(PlainAndFirstEstimateJacobians, LinearChain, ::testing::Bool());

// An estimate of a calibrated chain against the augmented reference xr, Pr (15 + 3): the states
// into *dx, the largest covariance difference (as correlations, the states' and c's blocks) into
// *dp, c's largest difference in its sigmas into *dc.
void CompareAugmented(const EarthModel& earth, const EstimateEpoch& e, const Eigen::VectorXd& xr,
                      const Eigen::MatrixXd& Pr, StateDiff* dx, double* dp, double* dc) {
  Vector15d x;
  Matrix15d P;
  ToTangent(earth, e, &x, &P);
  dx->Add(x, xr.head<15>());
  *dp = std::max(*dp, CovarianceDifference(P, Pr.topLeftCorner<15, 15>()));
  ASSERT_EQ(e.calibration.size(), 3);
  ASSERT_EQ(e.calibration_P.rows(), 3);
  const Eigen::Vector3d sc = Pr.bottomRightCorner<3, 3>().diagonal().cwiseSqrt();
  *dc = std::max(*dc, (e.calibration - xr.tail<3>()).cwiseQuotient(sc).cwiseAbs().maxCoeff());
  *dp = std::max(
      *dp, (sc.cwiseInverse().asDiagonal() * (e.calibration_P - Pr.bottomRightCorner<3, 3>()) *
            sc.cwiseInverse().asDiagonal())
               .cwiseAbs()
               .maxCoeff());
}

// The window with a calibration block on a calibrated chain: online against the augmented
// Kalman filter, lagged against its fixed-lag RTS, the states' blocks and the calibration's (its
// estimate and covariance; the output keeps no cross-covariance).
TEST(LinearChainWindow, CalibrationEqualsTheAugmentedKalmanFilterAndFixedLagRts) {
  const Chain c = MakeChain(60, 20, 27, 14, true);
  const AugmentedReference ref(c);
  const SmootherOptions o = ChainOptions(false);
  WindowReport rep;
  const Trajectory t = smoothers::WindowOn(c.setup, o, nullptr, &rep);
  EXPECT_EQ(rep.unusable_solves, 0);
  const EarthModel& earth = *c.setup.earth;
  ASSERT_EQ(t.online.size(), c.setup.meas.size() + 1);
  StateDiff dx;
  double dp = 0.0, dc = 0.0;
  for (const EstimateEpoch& e : t.online) {
    const std::size_t k = NodeAt(c, e.t);
    CompareAugmented(earth, e, ref.xf[k], ref.Pf[k], &dx, &dp, &dc);
  }
  std::printf(
      "calibrated chain, online vs augmented Kalman filter: down %.2g m, the rest %.2g, "
      "calibration %.2g sigma, covariance %.2g\n",
      dx.down, dx.rest, dc, dp);
  EXPECT_LT(dx.InTolerances(), 1.0);
  EXPECT_LT(dc, kTolerance);
  EXPECT_LT(dp, kTolerance);
  ASSERT_EQ(t.epochs.size(), c.setup.meas.size() + 1);
  dx = StateDiff();
  dp = dc = 0.0;
  for (const EstimateEpoch& e : t.epochs) {
    const std::size_t k = NodeAt(c, e.t);
    Eigen::VectorXd xr;
    Eigen::MatrixXd Pr;
    ref.Smoothed(k, LagEnd(c, k, o.window), &xr, &Pr);
    CompareAugmented(earth, e, xr, Pr, &dx, &dp, &dc);
  }
  // The calibration is learnt (else the check would compare priors): its last sigma well below
  // the prior's.
  const Eigen::MatrixXd& Pl = ref.Pf.back();
  double learnt = 0.0;
  for (int i = 0; i < 3; ++i)
    learnt = std::max(learnt, std::sqrt(Pl(15 + i, 15 + i)) / c.setup.calibration_sigma(i));
  std::printf(
      "calibrated chain, lagged vs augmented fixed-lag RTS: down %.2g m, the rest %.2g, "
      "calibration %.2g sigma, covariance %.2g; last sigma / prior at most %.3f\n",
      dx.down, dx.rest, dc, dp, learnt);
  EXPECT_LT(dx.InTolerances(), 1.0);
  EXPECT_LT(dc, kTolerance);
  EXPECT_LT(dp, kTolerance);
  EXPECT_LT(learnt, 0.5);
}

// An unusable solve (Ceres' evaluation failing, as at a NaN) at one epoch: reported, the
// prediction kept there, every output finite, and the next epoch's solve back on the filter.
TEST(LinearChainWindow, SurvivesAnUnusableSolve) {
  Chain c = MakeChain(60, 20, 27, 11);
  const Reference ref(c);
  constexpr int kFailState = 12;
  auto* motion = static_cast<LinearMotion*>(c.setup.motion.get());
  motion->fail_state = kFailState;
  // The window evaluates a new motion factor once for the prediction's covariance, then Ceres
  // evaluates it: its second evaluation is the solve's first.
  motion->fail_at = 2;
  WindowReport rep;
  const Trajectory t = smoothers::WindowOn(c.setup, ChainOptions(false), nullptr, &rep);
  ASSERT_EQ(rep.unusable_solves, 1);
  bool logged = false;
  for (const std::string& line : t.log) logged |= line.find("solve unusable") != std::string::npos;
  EXPECT_TRUE(logged);
  const TimeNs t_fail = c.setup.nodes[kFailState].t;
  ASSERT_EQ(t.online.size(), c.setup.meas.size() + 1);
  StateDiff after;
  for (const EstimateEpoch& e : t.online) {
    Vector15d x;
    Matrix15d P;
    ToTangent(*c.setup.earth, e, &x, &P);
    ASSERT_TRUE(x.allFinite() && P.allFinite()) << "at t = " << e.t;
    const std::size_t k = NodeAt(c, e.t);
    if (e.t == t_fail) {
      // The prediction from the state before (the filter's), not the update.
      EXPECT_LT((x - ref.xp[k]).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_GT((x - ref.xf[k]).cwiseAbs().maxCoeff(), 1e-3);
    } else if (e.t > t_fail) {
      after.Add(x, ref.xf[k]);
    }
  }
  EXPECT_LT(after.InTolerances(), 1.0) << "the epochs after the failed solve";
  for (const EstimateEpoch& e : t.epochs) {
    Vector15d x;
    Matrix15d P;
    ToTangent(*c.setup.earth, e, &x, &P);
    ASSERT_TRUE(x.allFinite() && P.allFinite()) << "lagged, at t = " << e.t;
  }
}

TEST(LinearChainBatch, EqualsRtsOverTheWholeChain) {
  const Chain c = MakeChain(60, 20, 27, 12);
  const Reference ref(c);
  BatchReport rep;
  const Trajectory t = smoothers::BatchOn(c.setup, ChainOptions(false), {}, nullptr, &rep);
  ASSERT_TRUE(rep.usable);
  ASSERT_EQ(t.epochs.size(), c.setup.meas.size() + 1);
  StateDiff dx;
  double dp = 0.0;
  for (const EstimateEpoch& e : t.epochs) {
    const std::size_t k = NodeAt(c, e.t);
    Vector15d x, xr;
    Matrix15d P, Pr;
    ToTangent(*c.setup.earth, e, &x, &P);
    ref.Smoothed(k, c.setup.nodes.size() - 1, &xr, &Pr);
    dx.Add(x, xr);
    dp = std::max(dp, CovarianceDifference(P, Pr));
  }
  std::printf("batch vs RTS: down %.2g m, the rest %.2g, covariance %.2g\n", dx.down, dx.rest, dp);
  EXPECT_LT(dx.InTolerances(), 1.0) << "state against RTS";
  EXPECT_LT(dp, kTolerance) << "covariance against RTS";
}

// batch with the calibration block on the calibrated chain: RTS of the augmented state over the
// whole chain, at every epoch (the one static estimate and its marginal covariance).
TEST(LinearChainBatch, CalibrationEqualsTheAugmentedRts) {
  const Chain c = MakeChain(60, 20, 27, 15, true);
  const AugmentedReference ref(c);
  BatchReport rep;
  const Trajectory t = smoothers::BatchOn(c.setup, ChainOptions(false), {}, nullptr, &rep);
  ASSERT_TRUE(rep.usable);
  ASSERT_EQ(t.epochs.size(), c.setup.meas.size() + 1);
  StateDiff dx;
  double dp = 0.0, dc = 0.0;
  for (const EstimateEpoch& e : t.epochs) {
    const std::size_t k = NodeAt(c, e.t);
    Eigen::VectorXd xr;
    Eigen::MatrixXd Pr;
    ref.Smoothed(k, c.setup.nodes.size() - 1, &xr, &Pr);
    CompareAugmented(*c.setup.earth, e, xr, Pr, &dx, &dp, &dc);
  }
  std::printf(
      "calibrated chain, batch vs augmented RTS: down %.2g m, the rest %.2g, calibration %.2g "
      "sigma, covariance %.2g\n",
      dx.down, dx.rest, dc, dp);
  // Ceres' one sparse Cholesky solve of the bordered problem is less exact than the window's
  // small ones (the states to 4.5e-10, the calibration to 1.5e-9 of its sigma, the same at a
  // function tolerance of 1e-15): held to 1e-8 here.
  EXPECT_LT(dx.InTolerances(), 1.0);
  EXPECT_LT(dc, 10 * kTolerance);
  EXPECT_LT(dp, kTolerance);
}

TEST(LinearChainCrlb, BoundsAreTheKalmanFilterAndRtsSigmas) {
  const Chain c = MakeChain(60, 20, 27, 13);
  const Reference ref(c);
  const SmootherOptions o = ChainOptions(false);
  const Trajectory t = smoothers::CrlbOn(c.setup, o, c.truth);
  ASSERT_EQ(t.bounds.size(), c.setup.meas.size() + 1);
  const EarthModel& earth = *c.setup.earth;
  const std::size_t n = c.setup.nodes.size();
  double d_s = 0.0, d_f = 0.0, d_l = 0.0;
  for (const BoundEpoch& b : t.bounds) {
    const std::size_t k = NodeAt(c, b.t);
    const auto sigma = [&](const Matrix15d& P_tangent) -> Vector15d {
      return TangentCovarianceToFilter(earth, c.truth[k], P_tangent).diagonal().cwiseSqrt();
    };
    const auto rel = [](const Vector15d& got, const Vector15d& want) {
      return ((got - want).cwiseQuotient(want)).cwiseAbs().maxCoeff();
    };
    Vector15d x;
    Matrix15d Ps, Pl;
    ref.Smoothed(k, n - 1, &x, &Ps);
    ref.Smoothed(k, LagEnd(c, k, o.window), &x, &Pl);
    d_s = std::max(d_s, rel(b.smoothing, sigma(Ps)));
    d_f = std::max(d_f, rel(b.filtering, sigma(ref.Pf[k])));
    d_l = std::max(d_l, rel(b.lag, sigma(Pl)));
  }
  std::printf("crlb sigmas, relative: S %.2g, F %.2g, L %.2g\n", d_s, d_f, d_l);
  EXPECT_LT(d_s, kTolerance) << "S against RTS over the chain";
  EXPECT_LT(d_f, kTolerance) << "F against the Kalman filter";
  EXPECT_LT(d_l, kTolerance) << "L against the fixed-lag RTS";
}

}  // namespace
}  // namespace seanav
