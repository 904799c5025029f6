// The smoothers (window, batch) and the bound (crlb) against independent references: the
// block-tridiagonal recursions against dense inverses, the robust-loss Hessian against its
// closed form, batch's cost against the chi-square expectation, batch against rts and window's
// online estimate against eskf (the same problem solved another way), and window against batch
// when no state leaves it. Fixed seeds; lines "[figure]" are quoted in the closing notes.
#include "seanav/solvers/smoother.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../../solvers/src/smoothers/chain.h"
#include "seanav/core/earth.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

using smoothers::ChainInformation;

sim::Scenario Load(const std::string& name) {
  return sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml");
}

const Dataset& Coastal() {
  static const Dataset d = [] {
    sim::SimulationOptions so;
    so.seed = 3;
    return sim::Simulate(Load("coastal"), so);
  }();
  return d;
}

Matrix15d RandomSpd(std::mt19937* rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 15, 20> a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n(*rng);
  return scale * a * a.transpose() / 20.0;
}

// A random chain: unary blocks on every state, a coupling between neighbours (as an IMU factor's
// information: positive semidefinite over the pair).
ChainInformation RandomChain(std::size_t n, std::mt19937* rng) {
  ChainInformation info(n);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) info.unary[k] = RandomSpd(rng, 0.3);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    Eigen::Matrix<double, 15, 30> j;
    for (int i = 0; i < j.size(); ++i) j.data()[i] = g(*rng);
    const Eigen::Matrix<double, 30, 30> h = j.transpose() * j;
    info.a[k] = h.topLeftCorner<15, 15>();
    info.c[k] = h.topRightCorner<15, 15>();
    info.e[k] = h.bottomRightCorner<15, 15>();
  }
  return info;
}

// The dense information of states 0..last from the factors among them (the unary ones and the
// couplings within the range).
Eigen::MatrixXd Dense(const ChainInformation& info, std::size_t last) {
  const std::size_t n = last + 1;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(15 * n, 15 * n);
  for (std::size_t k = 0; k < n; ++k) h.block<15, 15>(15 * k, 15 * k) += info.unary[k];
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h.block<15, 15>(15 * k, 15 * k) += info.a[k];
    h.block<15, 15>(15 * k, 15 * (k + 1)) += info.c[k];
    h.block<15, 15>(15 * (k + 1), 15 * k) += info.c[k].transpose();
    h.block<15, 15>(15 * (k + 1), 15 * (k + 1)) += info.e[k];
  }
  return h;
}

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(SmootherChain, RecursionsEqualDenseInverses) {
  std::mt19937 rng(7);
  const std::size_t n = 12;
  const ChainInformation info = RandomChain(n, &rng);
  const Eigen::MatrixXd full = Dense(info, n - 1).inverse();
  const std::vector<Matrix15d> sigma = smoothers::Marginals(info);
  const std::vector<Matrix15d> filtering = smoothers::FilteringInformation(info);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    worst = std::max(worst, RelativeError(sigma[k], full.block<15, 15>(15 * k, 15 * k)));
    // Filtering: the marginal of the last state of the chain cut after k.
    const Eigen::MatrixXd upto = Dense(info, k).inverse();
    worst =
        std::max(worst, RelativeError(filtering[k].inverse(), upto.block<15, 15>(15 * k, 15 * k)));
    // Lag: state k in the chain cut after k + 3.
    const std::size_t last = std::min(n - 1, k + 3);
    const Eigen::MatrixXd lag = Dense(info, last).inverse();
    worst =
        std::max(worst, RelativeError(smoothers::LagInformation(info, filtering, k, last).inverse(),
                                      lag.block<15, 15>(15 * k, 15 * k)));
  }
  std::printf("[figure] chain recursions vs dense inverses, 12 states: %.1e relative\n", worst);
  EXPECT_LT(worst, 1e-9);
}

// The bordered information of a chain with static calibration elements (batch's, crlb's): the
// state marginals, the calibration's and the cross-covariances, the augmented filtering and lag
// informations, against dense inverses.
TEST(SmootherChain, BorderedRecursionsEqualTheDenseInverses) {
  std::mt19937 rng(8);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t n = 10;
  const int m = 7;
  const ChainInformation plain = RandomChain(n, &rng);
  ChainInformation info(n, m, true);
  info.unary = plain.unary;
  info.a = plain.a;
  info.c = plain.c;
  info.e = plain.e;
  // Each link's factor also reads the calibration, J = [J_k J_k+1 J_c] (15 rows), and every
  // second state has a unary factor that does too, J = [J_k J_c] (6 rows).
  std::vector<Eigen::MatrixXd> link(n - 1), unary(n);
  const auto add = [&](std::size_t k, const Eigen::MatrixXd& J, int state_cols) {
    smoothers::Linearized l;
    l.r = smoothers::ResidualVector::Zero(J.rows());
    l.J = J.leftCols(state_cols);
    l.g = smoothers::FactorGradient::Zero(state_cols);
    l.Jc = J.rightCols(m);
    l.gc = Eigen::VectorXd::Zero(m);
    info.Add(k, l);
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (k + 1 < n) {
      link[k].resize(15, 30 + m);
      for (int i = 0; i < link[k].size(); ++i) link[k].data()[i] = 0.3 * g(rng);
      add(k, link[k], 30);
    }
    if (k % 2 == 1) {
      unary[k].resize(6, 15 + m);
      for (int i = 0; i < unary[k].size(); ++i) unary[k].data()[i] = 0.3 * g(rng);
      add(k, unary[k], 15);
    }
  }
  info.AddCalibration(Eigen::MatrixXd::Identity(m, m));
  // The dense information of states 0..last and c from the factors among them.
  const auto dense = [&](std::size_t last) {
    const int ns = static_cast<int>(15 * (last + 1));
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(ns + m, ns + m);
    h.topLeftCorner(ns, ns) = Dense(plain, last);
    h.bottomRightCorner(m, m) += Eigen::MatrixXd::Identity(m, m);
    for (std::size_t k = 0; k <= last; ++k) {
      if (k + 1 <= last) {
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(15, ns + m);
        J.middleCols(15 * k, 30) = link[k].leftCols(30);
        J.rightCols(m) = link[k].rightCols(m);
        h += J.transpose() * J;
      }
      if (unary[k].size()) {
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, ns + m);
        J.middleCols(15 * k, 15) = unary[k].leftCols(15);
        J.rightCols(m) = unary[k].rightCols(m);
        h += J.transpose() * J;
      }
    }
    return h;
  };
  // The marginal of (x_k, c) in a dense covariance of states 0..last and c.
  const auto joint = [&](const Eigen::MatrixXd& P, std::size_t k) {
    const Eigen::Index ns = P.rows() - m;
    Eigen::MatrixXd out(15 + m, 15 + m);
    out.topLeftCorner(15, 15) = P.block(15 * k, 15 * k, 15, 15);
    out.topRightCorner(15, m) = P.block(15 * k, ns, 15, m);
    out.bottomLeftCorner(m, 15) = P.block(ns, 15 * k, m, 15);
    out.bottomRightCorner(m, m) = P.bottomRightCorner(m, m);
    return out;
  };
  const Eigen::MatrixXd full = dense(n - 1).inverse();
  smoothers::CalibrationMarginals cal;
  const std::vector<Matrix15d> sigma = smoothers::Marginals(info, &cal);
  const std::vector<Eigen::MatrixXd> filtering = smoothers::AugmentedFilteringInformation(info);
  double worst = RelativeError(cal.P, full.bottomRightCorner(m, m));
  for (std::size_t k = 0; k < n; ++k) {
    worst = std::max(worst, RelativeError(sigma[k], full.block<15, 15>(15 * k, 15 * k)));
    worst = std::max(worst, RelativeError(cal.cross[k], full.block(15 * k, 15 * n, 15, m)));
    worst = std::max(worst, RelativeError(filtering[k].inverse(), joint(dense(k).inverse(), k)));
    const std::size_t last = std::min(n - 1, k + 3);
    worst = std::max(
        worst, RelativeError(smoothers::AugmentedLagInformation(info, filtering, k, last).inverse(),
                             joint(dense(last).inverse(), k)));
  }
  std::printf("[figure] bordered chain recursions vs dense inverses, 10 states + 7: %.1e\n", worst);
  EXPECT_LT(worst, 1e-9);
  // The border changes the states' marginals (else the test above would prove nothing).
  EXPECT_GT(RelativeError(smoothers::Marginals(plain)[3], sigma[3]), 1e-3);
  EXPECT_THROW(smoothers::AugmentedFilteringInformation(plain), std::logic_error);
}

// A residual r(x) = x - z in 3-D with a robust loss: Linearize's J^T J must be the Gauss-Newton
// Hessian of 1/2 rho(|r|^2), J_raw^T (rho' I + 2 rho'' r r^T) J_raw, where positive.
class Offset final : public ceres::CostFunction {
 public:
  Offset() {
    set_num_residuals(3);
    for (int i = 0; i < 5; ++i) mutable_parameter_block_sizes()->push_back(i == 1 ? 4 : 3);
  }
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    for (int i = 0; i < 3; ++i) r[i] = p[0][i] - (i == 0 ? 2.0 : 0.5);
    if (j)
      for (int b = 0; b < 5; ++b)
        if (j[b]) {
          const int size = b == 1 ? 4 : 3;
          for (int i = 0; i < 3 * size; ++i) j[b][i] = 0.0;
          if (b == 0)
            for (int i = 0; i < 3; ++i) j[0][i * 3 + i] = 1.0;
        }
    return true;
  }
};

TEST(SmootherChain, RobustLossGivesTheGaussNewtonHessianOfRho) {
  smoothers::StateBlocks x;
  x.Set(ImuState{});
  const std::vector<double*> p = {x.p, x.q, x.v, x.bg, x.ba};
  const Offset f;
  for (double scale : {0.5, 3.0, 30.0}) {
    const ceres::CauchyLoss cauchy(scale);
    const ceres::HuberLoss huber(scale);
    for (const ceres::LossFunction* loss : {static_cast<const ceres::LossFunction*>(&cauchy),
                                            static_cast<const ceres::LossFunction*>(&huber)}) {
      const smoothers::Linearized l = smoothers::Linearize(f, loss, p.data());
      const Eigen::Vector3d r = l.r;
      const double s = r.squaredNorm();
      double rho[3];
      loss->Evaluate(s, rho);
      Eigen::Matrix3d expected = rho[1] * Eigen::Matrix3d::Identity();
      const double along = std::max(0.0, rho[1] + 2.0 * rho[2] * s);
      expected += (along - rho[1]) * r * r.transpose() / s;
      const Eigen::Matrix3d got = (l.J.transpose() * l.J).topLeftCorner<3, 3>();
      EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << "scale " << scale;
      EXPECT_NEAR(l.g(0), rho[1] * r(0), 1e-12);
    }
  }
}

struct Compared {
  double pos = 0.0, vel = 0.0, yaw = 0.0;  // in sigmas of the second estimate
};

// Per epoch (matched by time), |a - b| over b's sigma; the q-quantile over the epochs after
// t_min (s).
Compared Compare(const std::vector<EstimateEpoch>& a, const std::vector<EstimateEpoch>& b,
                 double t_min, double q) {
  std::vector<double> pos, vel, yaw;
  std::size_t j = 0;
  for (const EstimateEpoch& x : a) {
    while (j < b.size() && b[j].t < x.t) ++j;
    if (j == b.size() || b[j].t != x.t || NsToSeconds(x.t) < t_min) continue;
    const EstimateEpoch& y = b[j];
    const Eigen::Vector3d dp = earth::NedDifference(x.pos, y.pos);
    for (int i = 0; i < 3; ++i) {
      pos.push_back(std::abs(dp(i)) / std::sqrt(y.P(kPos + i, kPos + i)));
      vel.push_back(std::abs(x.v_n(i) - y.v_n(i)) / std::sqrt(y.P(kVel + i, kVel + i)));
    }
    const Eigen::Vector3d phi = so3::Log(Eigen::Matrix3d(
        (x.q_nb * y.q_nb.conjugate()).normalized().toRotationMatrix()));  // n-side error
    yaw.push_back(std::abs(phi(2)) / std::sqrt(y.P(kAtt + 2, kAtt + 2)));
  }
  const auto quantile = [q](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  return {quantile(pos), quantile(vel), quantile(yaw)};
}

OptionValues GateOff() { return {{"gate_probability", "0"}}; }

// batch minimizes the same cost rts approximates by linearization: at the 99th percentile of
// epochs within 0.1 sigma (rts's). The gates are off: their 0.1% false alarms would otherwise
// remove different fixes from each.
TEST(Smoothers, BatchAgreesWithRts) {
  const Trajectory rts = MakeEstimator("rts", GateOff())->Run(Coastal());
  const Trajectory batch = MakeEstimator("batch", GateOff())->Run(Coastal());
  const Compared c = Compare(batch.epochs, rts.epochs, 0.0, 0.99);
  std::printf(
      "[figure] coastal seed 3, batch vs rts at the 99th percentile of epochs: position "
      "%.3f, velocity %.3f, yaw %.3f sigma\n",
      c.pos, c.vel, c.yaw);
  EXPECT_LT(c.pos, 0.1);
  EXPECT_LT(c.vel, 0.1);
  EXPECT_LT(c.yaw, 0.1);
}

// The window's newest state is the filter's estimate of the same problem: after 300 s within
// 0.05 sigma at every epoch.
TEST(Smoothers, WindowOnlineAgreesWithEskf) {
  const Trajectory eskf = MakeEstimator("eskf", GateOff())->Run(Coastal());
  const Trajectory window = MakeEstimator("window", GateOff())->Run(Coastal());
  const Compared c = Compare(window.online, eskf.epochs, 300.0, 1.0);
  std::printf(
      "[figure] coastal seed 3, window online vs eskf after 300 s, worst epoch: "
      "position %.3f, velocity %.3f, yaw %.3f sigma\n",
      c.pos, c.vel, c.yaw);
  EXPECT_LT(c.pos, 0.05);
  EXPECT_LT(c.vel, 0.05);
  EXPECT_LT(c.yaw, 0.05);
}

// At the optimum of a model-matched problem, 2 * cost is chi-square with m - n degrees of
// freedom: the cost lies within 3 standard deviations, sqrt((m - n) / 2), of (m - n) / 2.
TEST(Smoothers, BatchCostIsItsChiSquareExpectation) {
  BatchReport r;
  (void)RunBatch(Coastal(), SmootherOptions{}, &r);
  const double dof = r.num_residuals - r.num_tangent_parameters;
  const double z = (r.final_cost - dof / 2.0) / std::sqrt(dof / 2.0);
  std::printf(
      "[figure] coastal seed 3 batch: cost %.1f -> %.1f in %d iterations; (m - n)/2 = "
      "%.1f, %.2f standard deviations off\n",
      r.initial_cost, r.final_cost, r.iterations, dof / 2.0, z);
  EXPECT_TRUE(r.usable);
  EXPECT_LT(std::abs(z), 3.0);
  EXPECT_LT(r.initial_cost - r.final_cost, 50.0);  // rts starts next to the optimum
}

// A window longer than the voyage, solved to convergence with the same bias linearization
// points, holds the batch problem: the same solution.
TEST(Smoothers, WindowLongerThanTheVoyageEqualsBatch) {
  sim::SimulationOptions so;
  so.seed = 2;
  const Dataset d = sim::Simulate(Load("paper_turn"), so);
  SmootherOptions o;
  o.window = 1e6;
  o.window_iterations = 100;
  o.batch_iterations = 100;
  o.function_tolerance = 1e-15;  // to convergence
  o.gate_probability = 0.0;
  // The same bias linearization points: every IMU factor integrated at the initial bias
  // estimate and never re-integrated (re-integration keeps a factor's first whitening, so the
  // cost functions are equal only if the factors were made at the same bias).
  o.imu_bias_at_initial = true;
  o.relinearize_gyro_bias = 1e9;
  o.relinearize_accel_bias = 1e9;
  WindowReport wr;
  BatchReport br;
  const Trajectory window = RunWindow(d, o, &wr);
  const Trajectory batch = RunBatch(d, o, &br);
  EXPECT_NEAR(wr.final_cost, br.final_cost, 1e-6 * br.final_cost);
  ASSERT_EQ(window.epochs.size(), batch.epochs.size());
  double dp = 0.0, dv = 0.0, da = 0.0;
  for (std::size_t k = 0; k < batch.epochs.size(); ++k) {
    const EstimateEpoch &w = window.epochs[k], &b = batch.epochs[k];
    ASSERT_EQ(w.t, b.t);
    dp = std::max(dp, earth::NedDifference(w.pos, b.pos).cwiseAbs().maxCoeff());
    dv = std::max(dv, (w.v_n - b.v_n).cwiseAbs().maxCoeff());
    // Attitude without regard to the quaternion's sign.
    da = std::max(da, so3::Log(Eigen::Matrix3d((w.q_nb * b.q_nb.conjugate()).toRotationMatrix()))
                          .cwiseAbs()
                          .maxCoeff());
  }
  std::printf(
      "[figure] paper_turn seed 2, window (no state leaves) vs batch: %.1e m, %.1e m/s, "
      "%.1e rad\n",
      dp, dv, da);
  EXPECT_LT(dp, 1e-5);
  EXPECT_LT(dv, 1e-7);
  EXPECT_LT(da, 1e-7);
}

TEST(Smoothers, CrlbOrdersItsBoundsAndNeedsTheTruth) {
  const Trajectory b = MakeEstimator("crlb")->Run(Coastal());
  ASSERT_FALSE(b.bounds.empty());
  EXPECT_TRUE(b.epochs.empty());
  // Within the last window's lag S and L are one quantity from two recursions: their rounding
  // reaches 4e-9 relative there (coastal's end, with the velocity fixes' input noise).
  int disordered = 0;
  for (const BoundEpoch& e : b.bounds)
    for (int i = 0; i < kErrorStateDim; ++i)
      disordered +=
          !(e.smoothing(i) <= e.lag(i) * (1 + 1e-8) && e.lag(i) <= e.filtering(i) * (1 + 1e-8));
  EXPECT_EQ(disordered, 0) << "S <= L <= F in every component";
  Dataset no_truth = Coastal();
  no_truth.truth.clear();
  try {
    (void)MakeEstimator("crlb")->Run(no_truth);
    FAIL() << "crlb ran without a truth";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("truth"), std::string::npos) << e.what();
  }
}

// A cold start (standalone GNSS, 3 deg of roll and pitch and 20 deg of heading uncertainty, half
// a metre per second of velocity): the first velocity fixes disagree with the prediction, the
// window refuses them, re-acquires after three in a row, and comes out with every output finite
// the heading found (within a degree 600 s in, after three turns, on this seed; over 20 seeds the
// issue's target of 1 deg 120 s after the first turn is not met yet: docs/smoothers.md).
TEST(Smoothers, WindowSurvivesAColdStart) {
  sim::Scenario sc = Load("coastal");
  sc.name = "coastal_cold_start";
  sc.gnss.sigma_pos = Eigen::Vector3d(2.5, 2.5, 4.0);
  sc.gnss.sigma_vel = Eigen::Vector3d(0.1, 0.1, 0.2);
  sc.initial_sigma.pos = Eigen::Vector3d(2.5, 2.5, 4.0);
  sc.initial_sigma.vel = Eigen::Vector3d(0.5, 0.5, 0.5);
  sc.initial_sigma.att = Eigen::Vector3d(3.0, 3.0, 20.0) * M_PI / 180.0;
  sim::SimulationOptions so;
  so.seed = 2;
  const Dataset d = sim::Simulate(sc, so);
  WindowReport rep;
  const Trajectory t = RunWindow(d, SmootherOptions{}, &rep);
  // The heading starts tens of degrees off: the first Gauss-Newton steps raise the cost and are
  // retried with a cautious trust region (before that retry the window did not move for the
  // first 30 s of this run, refusing the fixes).
  EXPECT_GE(rep.cautious_solves, 1);
  bool finite = true;
  for (const std::vector<EstimateEpoch>* v : {&t.epochs, &t.online})
    for (const EstimateEpoch& e : *v)
      finite = finite && e.v_n.allFinite() && e.q_nb.coeffs().allFinite() && e.P.allFinite() &&
               std::isfinite(e.pos.lat) && std::isfinite(e.pos.h);
  EXPECT_TRUE(finite);
  int reacquired = 0;
  for (const Innovation& in : t.innovations) reacquired += in.reacquire_scale > 0.0;
  // The heading 600 s in.
  for (const EstimateEpoch& e : t.epochs)
    if (e.t == d.info.initial.t + SecondsToNs(600.0)) {
      const TruthRecord tr = *std::find_if(d.truth.begin(), d.truth.end(),
                                           [&](const TruthRecord& r) { return r.t == e.t; });
      const Eigen::Vector3d phi =
          so3::Log(Eigen::Matrix3d((tr.q_nb * e.q_nb.conjugate()).toRotationMatrix()));
      std::printf(
          "[figure] cold start seed 2: window retried %d solves cautiously, re-acquired %d "
          "times; yaw error at 600 s %.3f deg\n",
          rep.cautious_solves, reacquired, phi(2) * 180.0 / M_PI);
      EXPECT_LT(std::abs(phi(2)), 1.0 * M_PI / 180.0);
    }
}

// First-estimate Jacobians change only how the oldest state's factors are linearized, at
// points within a fraction of a sigma of each other on model-matched data: the lagged estimates
// stay within 0.1 sigma of the plain window's at the 99th percentile (a wrong Jacobian, such as
// the quaternion block's mapping, would move them by sigmas or stop the solve).
TEST(Smoothers, FirstEstimateJacobiansChangeLittleWhereLinearizationIsGood) {
  const Trajectory plain = MakeEstimator("window")->Run(Coastal());
  const Trajectory fej =
      MakeEstimator("window", {{"first_estimate_jacobians", "true"}})->Run(Coastal());
  const Compared c = Compare(fej.epochs, plain.epochs, 0.0, 0.99);
  std::printf(
      "[figure] coastal seed 3, window with first-estimate Jacobians vs plain, 99th "
      "percentile: position %.4f, velocity %.4f, yaw %.4f sigma\n",
      c.pos, c.vel, c.yaw);
  EXPECT_LT(c.pos, 0.1);
  EXPECT_LT(c.vel, 0.1);
  EXPECT_LT(c.yaw, 0.1);
}

// Bit-for-bit equality of two trajectories' lagged estimates (positions, velocities, attitudes,
// biases, covariances).
bool Identical(const Trajectory& a, const Trajectory& b) {
  if (a.epochs.size() != b.epochs.size()) return false;
  for (std::size_t k = 0; k < a.epochs.size(); ++k) {
    const EstimateEpoch &x = a.epochs[k], &y = b.epochs[k];
    if (x.t != y.t || x.pos.lat != y.pos.lat || x.pos.lon != y.pos.lon || x.pos.h != y.pos.h ||
        x.v_n != y.v_n || x.q_nb.coeffs() != y.q_nb.coeffs() || x.b_g != y.b_g || x.b_a != y.b_a ||
        x.P != y.P)
      return false;
  }
  return true;
}

// The ablation earth_rotation=false (the preintegration takes ECEF as inertial, gravity with its
// centrifugal part; docs/preintegration.md) on coastal's first 365 s (a leg, a 45 deg turn, a
// leg): batch and window give finite estimates that differ from the default's; the default is
// earth_rotation=true bit for bit. On a flat-Earth voyage (paper_turn) the option changes nothing.
TEST(Smoothers, EarthRotationAblationChangesTheEstimatesOnlyWhenAsked) {
  sim::Scenario sc = Load("coastal");
  sc.segments.resize(3);
  sim::SimulationOptions so;
  so.seed = 3;
  const Dataset d = sim::Simulate(sc, so);
  for (const char* name : {"batch", "window"}) {
    const Trajectory def = MakeEstimator(name)->Run(d);
    const Trajectory on = MakeEstimator(name, {{"earth_rotation", "true"}})->Run(d);
    const Trajectory off = MakeEstimator(name, {{"earth_rotation", "false"}})->Run(d);
    EXPECT_TRUE(Identical(def, on)) << name;
    ASSERT_EQ(off.epochs.size(), def.epochs.size()) << name;
    bool finite = true;
    double dp = 0.0;  // m, largest position difference
    for (std::size_t k = 0; k < off.epochs.size(); ++k) {
      const EstimateEpoch &x = off.epochs[k], &y = def.epochs[k];
      finite = finite && x.v_n.allFinite() && x.q_nb.coeffs().allFinite() && x.P.allFinite() &&
               std::isfinite(x.pos.lat) && std::isfinite(x.pos.lon) && std::isfinite(x.pos.h);
      dp = std::max(dp, earth::NedDifference(x.pos, y.pos).norm());
    }
    EXPECT_TRUE(finite) << name;
    const eval::Summary s_def = eval::Summarize(eval::ComputeErrors(def, d));
    const eval::Summary s_off = eval::Summarize(eval::ComputeErrors(off, d));
    std::printf(
        "[figure] coastal first 365 s seed 3, %s: largest position change %.3f m; h_rms %.3f -> "
        "%.3f m, yaw_rms %.3f -> %.3f deg, attitude NEES %.2f -> %.2f without Earth rotation\n",
        name, dp, s_def.horizontal.rms, s_off.horizontal.rms, s_def.yaw.rms * 180.0 / M_PI,
        s_off.yaw.rms * 180.0 / M_PI, s_def.mean_nees_att, s_off.mean_nees_att);
    EXPECT_GT(dp, 1e-2) << name;
  }
  sim::SimulationOptions flat_so;
  flat_so.seed = 2;
  const Dataset flat = sim::Simulate(Load("paper_turn"), flat_so);
  ASSERT_TRUE(flat.info.earth.flat_earth);
  EXPECT_TRUE(Identical(MakeEstimator("batch")->Run(flat),
                        MakeEstimator("batch", {{"earth_rotation", "false"}})->Run(flat)));
}

// Realistic sensors (scale factors, misalignment, g-sensitivity, bias instability outside the
// model): the data set's imu.unmodelled errors as extra noise in the preintegration, bias random
// walk and bias prior (unmodelled_noise, the filter's honest noise) make batch's attitude
// covariance honest. Without them batch's attitude NEES was 14.6 on coastal realistic seed 1.
TEST(Smoothers, HonestImuNoiseMakesTheRealisticAttitudeCovarianceHonest) {
  sim::SimulationOptions so;
  so.seed = 1;
  so.model = "realistic";
  const Dataset d = sim::Simulate(Load("coastal"), so);
  ASSERT_FALSE(d.info.imu_unmodelled.IsZero());
  SmootherOptions with, without;
  without.unmodelled_noise = false;
  const double nees_with = eval::Summarize(eval::ComputeErrors(RunBatch(d, with), d)).mean_nees_att;
  const double nees_without =
      eval::Summarize(eval::ComputeErrors(RunBatch(d, without), d)).mean_nees_att;
  std::printf(
      "[figure] batch attitude NEES, coastal realistic seed 1: %.2f with honest noise, "
      "%.2f without\n",
      nees_with, nees_without);
  EXPECT_GT(nees_without, 6.0);
  EXPECT_LT(nees_with, 3.0);
  EXPECT_GT(nees_with, 0.5);
}

}  // namespace
}  // namespace seanav

namespace seanav {
namespace {

// batch refuses outliers by default (SmootherOptions::gate_probability): on coastal with 3% of
// its fixes moved 50 m in random directions it is as good as rts (whose filter gates them),
// where without the gate every outlier pulls the solution; on the clean voyage the gate refuses
// almost nothing.
TEST(Smoothers, BatchRefusesOutliersByDefault) {
  Dataset d = Coastal();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  int moved = 0;
  for (std::size_t k = 20; k < d.gnss.size(); ++k) {
    if (u(rng) >= 0.03) continue;
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d e =
        earth::GeodeticToEcef(d.gnss[k].pos) +
        earth::RotationEcefFromNed(d.gnss[k].pos.lat, d.gnss[k].pos.lon) * (50.0 * dir);
    d.gnss[k].pos = earth::EcefToGeodetic(e);
    ++moved;
  }
  const auto rms = [&](const Trajectory& t) {
    return eval::Summarize(eval::ComputeErrors(t, d)).norm3d.rms;
  };
  BatchReport gated, clean;
  const double r_rts = rms(MakeEstimator("rts")->Run(d));
  const double r_gated = rms(RunBatch(d, SmootherOptions{}, &gated));
  SmootherOptions off;
  off.gate_probability = 0.0;
  const double r_off = rms(RunBatch(d, off));
  (void)RunBatch(Coastal(), SmootherOptions{}, &clean);
  std::printf(
      "[figure] coastal seed 3 with %d fixes moved 50 m: 3D RMS rts %.3f m, batch %.3f m "
      "(%d refused), batch without the gate %.3f m; the clean voyage: %d refused\n",
      moved, r_rts, r_gated, gated.refused, r_off, clean.refused);
  EXPECT_GT(moved, 40);
  EXPECT_LT(r_gated, 1.05 * r_rts);
  EXPECT_GT(r_off, 1.5 * r_gated);
  EXPECT_GE(gated.refused, moved);  // every outlier, in position (its velocity is not moved)
  EXPECT_LT(gated.refused, moved + 20);
  EXPECT_LT(clean.refused, 20);  // of 3600 measurements
}

}  // namespace
}  // namespace seanav
