// The error-state filter: its transition against finite differences of the mechanization, its
// sub-interval covariance propagation against per-sample propagation, and the output contract.
#include "seanav/solvers/eskf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "seanav/core/so3.h"
#include "seanav/sim/simulate.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using namespace seanav::sim;

using Vec15 = Eigen::Matrix<double, 15, 1>;

// The conventions' retraction, written here independently of the solvers' own.
NominalState Plus(const EarthModel& earth, const NominalState& x, const Vec15& d) {
  NominalState y = x;
  y.nav.pos_llh_or_ned = earth.Displace(x.nav.pos_llh_or_ned, d.segment<3>(0));
  y.nav.v_n += d.segment<3>(3);
  y.nav.q_nb = so3::ExpQuat(Eigen::Vector3d(d.segment<3>(6))) * x.nav.q_nb;
  y.b_g += d.segment<3>(9);
  y.b_a += d.segment<3>(12);
  return y;
}
Vec15 Minus(const EarthModel& earth, const NominalState& a, const NominalState& b) {
  Vec15 d;
  d.segment<3>(0) = earth.Difference(a.nav.pos_llh_or_ned, b.nav.pos_llh_or_ned);
  d.segment<3>(3) = a.nav.v_n - b.nav.v_n;
  d.segment<3>(6) = so3::Log(
      Eigen::Matrix3d(a.nav.q_nb.toRotationMatrix() * b.nav.q_nb.toRotationMatrix().transpose()));
  d.segment<3>(9) = a.b_g - b.b_g;
  d.segment<3>(12) = a.b_a - b.b_a;
  return d;
}

// Propagates a true state (whose biases are the true ones) through `n` raw samples.
NominalState PropagateTrue(const MechanizationOptions& mo, const NominalState& x,
                           const ImuSample& raw, int n, TimeNs dt) {
  Strapdown ins(mo, x.nav);
  for (int k = 0; k < n; ++k) {
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = (raw.w_b - x.b_g) * NsToSeconds(dt);
    inc.dv = (raw.f_b - x.b_a) * NsToSeconds(dt);
    ins.Step(inc);
  }
  NominalState y = x;
  y.nav = ins.state();
  return y;
}

class Transition : public ::testing::TestWithParam<bool> {};

// The filter's accumulated Phi over 1 s (100 samples, per-sample second-order steps) equals the
// Jacobian of the mechanization map from initial error to final error, by central differences.
TEST_P(Transition, MatchesFiniteDifferencesOfTheMechanization) {
  const bool flat = GetParam();
  EarthModelOptions eo;
  eo.flat_earth = flat;
  eo.origin = {50 * earth::kDegToRad, 3 * earth::kDegToRad, 0.0};
  MechanizationOptions mo;
  mo.earth = eo;
  const EarthModel earth(eo);
  NominalState x;
  x.nav.pos_llh_or_ned = earth.FromGeodetic({50 * earth::kDegToRad, 3 * earth::kDegToRad, 20.0});
  x.nav.v_n = Eigen::Vector3d(8.0, 3.0, 0.2);
  x.nav.q_nb = so3::ExpQuat(Eigen::Vector3d(0.05, -0.03, 1.2));
  x.b_g = Eigen::Vector3d(1e-5, -2e-5, 3e-5);
  x.b_a = Eigen::Vector3d(0.01, -0.02, 0.015);
  // A raw sample: gravity reaction plus a turn and an acceleration.
  const Eigen::Vector3d g_n = earth.Gravity(x.nav.pos_llh_or_ned);
  ImuSample raw;
  raw.w_b = Eigen::Vector3d(0.01, -0.02, 0.05) + x.b_g;
  raw.f_b = x.nav.q_nb.conjugate() * (-g_n) + Eigen::Vector3d(0.5, -0.3, 0.1) + x.b_a;
  const TimeNs dt = 10'000'000;
  const int n = 100;

  FilterOptions fo;
  fo.covariance_interval = 0.0;
  fo.record_for_smoother = true;
  fo.noise_from_dataset = false;
  ErrorStateFilter f(fo, eo, x, ErrorCovariance::Identity());
  for (int k = 0; k < n; ++k) {
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = raw.w_b * NsToSeconds(dt);
    inc.dv = raw.f_b * NsToSeconds(dt);
    f.Propagate(inc);
  }
  const ErrorCovariance Phi = f.transition();
  const NominalState x1 = PropagateTrue(mo, x, raw, n, dt);
  // Per-column steps: large enough that the position change (>= 5e-5 m) dwarfs the 1.4e-9 m
  // resolution of a latitude in rad, small enough that the second-order terms stay < 1e-6.
  const double steps[5] = {0.1, 1e-2, 1e-4, 1e-5, 1e-3};
  Eigen::Matrix<double, 15, 15> Num;
  for (int i = 0; i < 15; ++i) {
    const double h = steps[i / 3];
    Vec15 d = Vec15::Zero();
    d(i) = h;
    const Vec15 ep = Minus(earth, PropagateTrue(mo, Plus(earth, x, d), raw, n, dt), x1);
    d(i) = -h;
    const Vec15 em = Minus(earth, PropagateTrue(mo, Plus(earth, x, d), raw, n, dt), x1);
    Num.col(i) = (ep - em) / (2 * h);
  }
  // Neglected: terms of order v/R ~ 1.4e-6 per s (position-error kinematics) and the
  // per-sample discretization; the largest entries are ~10 (v <- phi, v <- b_g).
  EXPECT_TRUE(test::MatricesNear(Phi, Num, 2e-5, 2e-5)) << (flat ? "flat" : "wgs84");
}
INSTANTIATE_TEST_SUITE_P(Eskf, Transition, ::testing::Values(false, true));

// Covariance at GNSS epochs with 0.1 s sub-intervals (the default) against per-sample
// propagation, on the harbour voyage (tight turns: the specific force turns fastest there).
TEST(Eskf, SubIntervalCovarianceMatchesPerSamplePropagation) {
  const Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml");
  SimulationOptions so;
  so.seed = 1;
  const Dataset d = Simulate(sc, so);
  FilterOptions a = EskfOptions(), b = EskfOptions();
  b.covariance_interval = 0.0;
  const Trajectory ta = RunFilter(d, a), tb = RunFilter(d, b);
  ASSERT_EQ(ta.epochs.size(), tb.epochs.size());
  double worst_sigma = 0.0, worst_pos = 0.0;
  for (std::size_t k = 0; k < ta.epochs.size(); ++k) {
    const Eigen::Matrix<double, 15, 1> sa = ta.epochs[k].P.diagonal().cwiseSqrt(),
                                       sb = tb.epochs[k].P.diagonal().cwiseSqrt();
    worst_sigma = std::max(worst_sigma, ((sa - sb).array() / sb.array()).abs().maxCoeff());
    worst_pos =
        std::max(worst_pos, earth::NedDifference(ta.epochs[k].pos, tb.epochs[k].pos).norm());
  }
  std::printf(
      "[figure] 0.1 s covariance sub-intervals vs per sample, harbour: worst sigma difference %.2e "
      "relative, "
      "worst position difference %.2e m\n",
      worst_sigma, worst_pos);
  EXPECT_LT(worst_sigma, 0.01);
  EXPECT_LT(worst_pos, 0.01);
}

TEST(Eskf, OutputsAnEpochPerFixWithTheFixTimeEvenBetweenImuRows) {
  Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
  sc.gnss.time_offset = 0.0037;  // fixes fall inside IMU intervals: the step must be split
  const Dataset d = Simulate(sc, SimulationOptions{});
  const Trajectory t = RunFilter(d, EskfOptions());
  ASSERT_EQ(t.epochs.size(), d.gnss.size() + 1);
  EXPECT_EQ(t.epochs[0].t, d.info.initial.t);
  for (std::size_t k = 0; k < d.gnss.size(); ++k) EXPECT_EQ(t.epochs[k + 1].t, d.gnss[k].t);
  EXPECT_EQ(t.innovations.size(), d.gnss.size());  // position only in paper_turn
  // Against the truth: the split keeps the filter as good as with aligned fixes (metre level).
  const Dataset& dd = d;
  double worst = 0.0;
  std::size_t j = 0;
  for (const EstimateEpoch& e : t.epochs) {
    while (j + 1 < dd.truth.size() && dd.truth[j + 1].t <= e.t) ++j;
    worst = std::max(worst, earth::NedDifference(dd.truth[j].pos, e.pos).head<2>().norm());
  }
  EXPECT_LT(worst, 10.0);  // truth at 10 Hz: up to 0.1 s x 3 m/s of offset, plus the filter error
}

}  // namespace
}  // namespace seanav

namespace seanav {
namespace {

using namespace seanav::sim;

// Every fix of `d` made to carry its velocity (its v_n as it is) with `sigma` m/s per axis.
void GiveEveryFixAVelocity(Dataset* d, double sigma) {
  d->info.gnss.velocity = true;
  d->info.gnss.sigma_vel = Eigen::Vector3d::Constant(sigma);
  for (GnssFix& f : d->gnss) {
    f.has_velocity = true;
    f.sigma_vel = Eigen::Vector3d::Constant(sigma);
  }
}

TEST(Eskf, FullGnssCovariancesReachTheUpdateAndLatencyMovesItsTime) {
  Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
  const Dataset d = Simulate(sc, SimulationOptions{});
  Dataset c = d;
  c.info.gnss.correlations = true;
  for (GnssFix& f : c.gnss) f.corr_pos = Eigen::Vector3d(0.5, -0.3, 0.2);
  const Trajectory a = RunFilter(d, EskfOptions()), b = RunFilter(c, EskfOptions());
  ASSERT_FALSE(a.innovations.empty());
  // Same prior at the first update: S differs by R's off-diagonal part alone.
  const Eigen::MatrixXd dS = b.innovations[0].S - a.innovations[0].S;
  const Eigen::Matrix3d dR = c.gnss[0].PositionCovariance() - d.gnss[0].PositionCovariance();
  EXPECT_TRUE(test::MatricesNear(dS, dR, 1e-12));
  EXPECT_GT(dR.cwiseAbs().maxCoeff(), 0.5);
  // A latency the data set states: every update at stamp - latency.
  Dataset l = d;
  l.info.gnss.latency = 0.25;
  const Trajectory tl = RunFilter(l, EskfOptions());
  ASSERT_EQ(tl.innovations.size(), a.innovations.size());
  for (std::size_t k = 0; k < tl.innovations.size(); ++k)
    EXPECT_EQ(tl.innovations[k].t, a.innovations[k].t - 250'000'000);
  // Velocities with a latency of their own (GnssSetup::velocity_latency): the velocity updates
  // at stamp - 0.4 s, the positions' still at stamp - 0.25 s. (paper_turn has no velocities:
  // every fix gets one, the gate off so that each is applied where it is scheduled.)
  GiveEveryFixAVelocity(&l, 0.5);
  Dataset l0 = l;
  l0.info.gnss.latency = 0.0;
  l.info.gnss.velocity_latency = 0.4;
  FilterOptions no_gate = EskfOptions();
  no_gate.gate_probability = 0.0;
  const Trajectory ta = RunFilter(l0, no_gate), tv = RunFilter(l, no_gate);
  ASSERT_EQ(tv.innovations.size(), ta.innovations.size());
  std::map<std::string, std::vector<TimeNs>> by_kind_a, by_kind_v;
  for (const Innovation& in : ta.innovations) by_kind_a[in.kind].push_back(in.t);
  for (const Innovation& in : tv.innovations) by_kind_v[in.kind].push_back(in.t);
  ASSERT_EQ(by_kind_v["gnss_velocity"].size(), by_kind_a["gnss_velocity"].size());
  ASSERT_FALSE(by_kind_v["gnss_velocity"].empty());
  for (std::size_t k = 0; k < by_kind_v["gnss_velocity"].size(); ++k) {
    EXPECT_EQ(by_kind_v["gnss_velocity"][k], by_kind_a["gnss_velocity"][k] - 400'000'000);
    EXPECT_EQ(by_kind_v["gnss_position"][k], by_kind_a["gnss_position"][k] - 250'000'000);
  }
}

}  // namespace
}  // namespace seanav

namespace seanav {
namespace {

using namespace seanav::sim;

// A GNSS velocity is predicted with the gyro rate of the IMU row its time falls in (through the
// lever arm), and that rate's white noise is density^2 over the ROW's interval, however the
// filter splits the row at the fix. A fix 1 us after a row's end is propagated to by a 1 us
// part of the next row: its S must be that of a fix on the row itself (the lever-arm term is
// continuous in the fix's time), not density^2 / 1 us (10^4 times the row's variance). The
// simulated antenna is at the IMU, so the 8 m arm's rotational velocity is a model error the
// gate (off here) would see; it is the same in both runs.
TEST(Eskf, RateNoiseOfAFixBetweenRowsIsTheRowsNotThePartsOne) {
  Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
  Dataset on_rows = Simulate(sc, SimulationOptions{});
  on_rows.info.gnss.lever_arm_b = Eigen::Vector3d(-2.0, 0.5, -8.0);
  GiveEveryFixAVelocity(&on_rows, 0.05);
  Dataset between = on_rows;
  for (GnssFix& f : between.gnss) f.t += 1000;  // 1 us into the next IMU row
  FilterOptions o = EskfOptions();
  o.gate_probability = 0.0;
  // No stationary updates: their rest windows end on IMU rows, so they would fall differently.
  o.aiding.zero_velocity = o.aiding.zero_angular_rate = false;
  const Trajectory a = RunFilter(on_rows, o), b = RunFilter(between, o);
  // The gyro's white noise through an 8 m lever arm over one 10 ms row, for scale.
  const double density = on_rows.info.imu_noise.gyro_noise;  // rad/s/sqrt(Hz)
  const double dt_row = 1.0 / on_rows.info.imu_rate_hz;
  const double sigma_row = density / std::sqrt(dt_row) * 8.0;  // m/s
  ASSERT_GT(sigma_row * sigma_row, 1e-3 * 0.05 * 0.05);        // the term is not negligible in R
  int compared = 0;
  std::map<TimeNs, const Innovation*> b_vel;
  for (const Innovation& in : b.innovations)
    if (in.kind == "gnss_velocity") b_vel[in.t] = &in;
  for (std::size_t k = 0; k < a.innovations.size() && compared < 10; ++k) {
    // After the first minute, once the heading has converged: early on, the two runs' different
    // rows (their noise) move the attitude enough to change H P H^T by ~sigma_row^2.
    if (a.innovations[k].kind != "gnss_velocity" || a.innovations[k].t < 60'000'000'000) continue;
    const auto it = b_vel.find(a.innovations[k].t + 1000);
    ASSERT_NE(it, b_vel.end()) << "no velocity update 1 us after " << a.innovations[k].t;
    // Apart by 1 us of motion and covariance growth and by the paths the two rows' rates gave
    // (up to 0.3 sigma_row^2, 0.1% of S, seen); density^2 over the 1 us part would add about
    // 1e4 sigma_row^2.
    const Eigen::MatrixXd dS = it->second->S - a.innovations[k].S;
    EXPECT_LT(dS.cwiseAbs().maxCoeff(), sigma_row * sigma_row) << "update " << k;
    ++compared;
  }
  EXPECT_EQ(compared, 10);
}

}  // namespace
}  // namespace seanav
