// The simulator: a perfect IMU through the mechanization reproduces the truth; the model-matched
// noise has the statistics it claims; the same seed gives the same data. Lines "[figure]" are
// quoted in the closing notes.
#include "seanav/sim/simulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seanav/core/mechanization.h"

namespace seanav::sim {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml";
}

// Runs the mechanization over a perfect data set from the true initial state; returns the
// worst horizontal and vertical position errors against the truth rows.
void RoundTrip(const std::string& name, double* horiz, double* vert, double* duration) {
  const Scenario sc = LoadScenario(ScenarioPath(name));
  SimulationOptions so;
  so.imu_grade = "perfect";
  so.perturb_initial = false;
  so.truth_rate_hz = 10.0;
  const Dataset d = Simulate(sc, so);
  MechanizationOptions mo;
  mo.earth = d.info.earth;
  Strapdown ins(mo, d.InitialNavState());
  const EarthModel& earth = ins.earth();
  TimeNs t_prev = d.info.initial.t;
  std::size_t j = 1;
  *horiz = *vert = 0.0;
  for (const ImuSample& s : d.imu) {
    ins.Step(ImuIncrement::FromSample(s, t_prev));
    t_prev = s.t;
    if (j < d.truth.size() && d.truth[j].t == s.t) {
      const Eigen::Vector3d e =
          earth.Difference(ins.state().pos_llh_or_ned, earth.FromGeodetic(d.truth[j].pos));
      *horiz = std::max(*horiz, e.head<2>().norm());
      *vert = std::max(*vert, std::abs(e(2)));
      ++j;
    }
  }
  ASSERT_EQ(j, d.truth.size());
  *duration = NsToSeconds(d.imu.back().t - d.info.initial.t);
}

TEST(Simulate, PerfectImuThroughTheMechanizationReproducesTheTruth) {
  struct Case {
    const char* name;
    double max_horizontal;  // m
  };
  // The target is under 1 cm after the 180 s paper scenarios; measured: a few um. The
  // bounds sit ~30x above what was measured so any modelling error fails them (a 1e-6 m/s^2
  // error in the specific force alone gives 1.6 m after 30 min). coastal has sea state 4 and
  // the IMU 5.4 m from the rotation centre: there the truth leaves out terms of order
  // |offset| v / R (~1e-6 m/s, the turn of the n-frame across the offset), measured 3.2 mm.
  for (const Case c : {Case{"paper_straight", 1e-4}, Case{"paper_turn", 1e-4},
                       Case{"harbour", 1e-3}, Case{"coastal", 1e-2}}) {
    double h, v, T;
    RoundTrip(c.name, &h, &v, &T);
    std::printf(
        "[figure] perfect IMU round trip %-15s %6.0f s: max horizontal %.2e m, vertical %.2e m\n",
        c.name, T, h, v);
    EXPECT_LT(h, c.max_horizontal) << c.name;
    EXPECT_LT(v, 1e-3) << c.name;
  }
}

// One hour at rest with white noise only: the sample standard deviation times sqrt(dt) is the
// noise density (within 3%; the sampling error for 360,000 samples is 0.12%).
TEST(Simulate, WhiteNoiseDensityIsRecovered) {
  ImuNoiseParams p;
  p.gyro_noise = 4.363e-5;   // 0.15 deg/sqrt(h)
  p.accel_noise = 1.667e-3;  // 0.1 m/s/sqrt(h)
  const double dt = 0.01;
  MatchedImuErrors err(p, dt, StreamSeed("noise_test", 0, "imu"));
  const int n = 360'000;
  Eigen::Array3d sw = Eigen::Array3d::Zero(), sw2 = sw, sf = sw, sf2 = sw;
  for (int k = 0; k < n; ++k) {
    const ImuSample m = err.Apply(ImuSample{});
    sw += m.w_b.array();
    sw2 += m.w_b.array().square();
    sf += m.f_b.array();
    sf2 += m.f_b.array().square();
  }
  const Eigen::Array3d gyro_density = ((sw2 / n - (sw / n).square()).sqrt()) * std::sqrt(dt);
  const Eigen::Array3d accel_density = ((sf2 / n - (sf / n).square()).sqrt()) * std::sqrt(dt);
  std::printf(
      "[figure] recovered gyro density %.4e %.4e %.4e (set %.4e); accel %.4e %.4e %.4e (set "
      "%.4e)\n",
      gyro_density(0), gyro_density(1), gyro_density(2), p.gyro_noise, accel_density(0),
      accel_density(1), accel_density(2), p.accel_noise);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(gyro_density(i) / p.gyro_noise, 1.0, 0.03);
    EXPECT_NEAR(accel_density(i) / p.accel_noise, 1.0, 0.03);
  }
}

// Bias random walk: over 4000 independent runs the variance of the bias after T seconds is
// sigma0^2 + K^2 T (sampling error of a variance: sqrt(2/4000) = 2.2%; bound 4 sigma).
TEST(Simulate, BiasRandomWalkGrowsAsItsDensitySays) {
  ImuNoiseParams p;
  p.gyro_bias_rw = 1.6e-7;
  p.accel_bias_rw = 1.6e-5;
  p.gyro_bias_sigma = 2e-6;
  const double dt = 0.01;
  const int runs = 4000, steps = 1000;  // T = 10 s
  double vg = 0.0, va = 0.0;
  for (int r = 0; r < runs; ++r) {
    MatchedImuErrors err(p, dt, StreamSeed("rw_test", static_cast<std::uint64_t>(r), "imu"));
    for (int k = 0; k < steps; ++k) err.Apply(ImuSample{});
    vg += err.gyro_bias().squaredNorm() / 3.0;
    va += err.accel_bias().squaredNorm() / 3.0;
  }
  vg /= runs;
  va /= runs;
  const double T = steps * dt;
  const double want_g = p.gyro_bias_sigma * p.gyro_bias_sigma + p.gyro_bias_rw * p.gyro_bias_rw * T;
  const double want_a = p.accel_bias_rw * p.accel_bias_rw * T;
  std::printf(
      "[figure] bias variance after %.0f s: gyro %.4e (theory %.4e), accel %.4e (theory %.4e)\n", T,
      vg, want_g, va, want_a);
  // 3 axes pooled: 12000 samples, relative sampling error sqrt(2/12000) = 1.3%.
  EXPECT_NEAR(vg / want_g, 1.0, 4 * 0.013);
  EXPECT_NEAR(va / want_a, 1.0, 4 * 0.013);
}

TEST(Simulate, GnssErrorsHaveTheirSigmaAtTheAntenna) {
  Scenario sc = LoadScenario(ScenarioPath("harbour"));
  SimulationOptions so;
  so.imu_grade = "perfect";
  so.truth_rate_hz = 1.0;  // truth rows at the GNSS epochs
  const Dataset d = Simulate(sc, so);
  const EarthModel earth(d.info.earth);
  Eigen::Array3d s2 = Eigen::Array3d::Zero();
  std::size_t n = 0, j = 0;
  for (const GnssFix& f : d.gnss) {
    while (j < d.truth.size() && d.truth[j].t < f.t) ++j;
    ASSERT_LT(j, d.truth.size());
    ASSERT_EQ(d.truth[j].t, f.t);
    const Eigen::Vector3d e = earth::NedDifference(f.pos, d.truth[j].antenna);
    s2 += e.array().square();
    ++n;
  }
  const Eigen::Array3d sigma = (s2 / static_cast<double>(n)).sqrt();
  std::printf(
      "[figure] GNSS position error sigma N %.3f E %.3f D %.3f m over %zu fixes (set %.1f %.1f "
      "%.1f)\n",
      sigma(0), sigma(1), sigma(2), n, sc.gnss.sigma_pos(0), sc.gnss.sigma_pos(1),
      sc.gnss.sigma_pos(2));
  // n = 846: the relative sampling error of a sigma is 1/sqrt(2n) = 2.4%; bound 4 of them.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sigma(i) / sc.gnss.sigma_pos(i), 1.0, 4 * 0.024);
}

TEST(Simulate, SameSeedSameDataOtherSeedOtherData) {
  const Scenario sc = LoadScenario(ScenarioPath("paper_turn"));
  SimulationOptions so;
  so.seed = 3;
  const Dataset a = Simulate(sc, so), b = Simulate(sc, so);
  so.seed = 4;
  const Dataset c = Simulate(sc, so);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  bool same = true, differ = false;
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    same = same && a.imu[i].w_b == b.imu[i].w_b && a.imu[i].f_b == b.imu[i].f_b;
    differ = differ || a.imu[i].f_b != c.imu[i].f_b;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differ);
  EXPECT_EQ(a.gnss[17].pos.lat, b.gnss[17].pos.lat);
  EXPECT_NE(a.gnss[17].pos.lat, c.gnss[17].pos.lat);
  EXPECT_EQ(a.info.initial.pos.lat, b.info.initial.pos.lat);
  // The truth does not depend on the seed, only the errors do.
  EXPECT_EQ(a.truth.back().pos.lat, c.truth.back().pos.lat);
}

TEST(Simulate, InitialEstimateErrorsFollowTheirSigmas) {
  // 400 seeds: sample sigma of the initial position and yaw errors against the scenario's.
  const Scenario sc = LoadScenario(ScenarioPath("paper_straight"));
  Scenario shortened = sc;
  shortened.segments.resize(1);  // 10 s at rest is enough
  const EarthModel earth(sc.earth);
  double sn = 0, syaw = 0;
  const int n = 400;
  for (int r = 0; r < n; ++r) {
    SimulationOptions so;
    so.seed = static_cast<std::uint64_t>(r);
    so.truth_rate_hz = 1.0;
    const Dataset d = Simulate(shortened, so);
    const Eigen::Vector3d dp = earth::NedDifference(d.truth[0].pos, d.info.initial.pos);
    sn += dp(0) * dp(0);
    const Eigen::Quaterniond dq = d.truth[0].q_nb * d.info.initial.q_nb.conjugate();  // Exp(phi_n)
    const double phi_d = 2.0 * std::atan2(dq.z(), dq.w());
    syaw += phi_d * phi_d;
  }
  EXPECT_NEAR(std::sqrt(sn / n) / sc.initial_sigma.pos(0), 1.0, 4 / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(syaw / n) / sc.initial_sigma.att(2), 1.0, 4 / std::sqrt(2.0 * n));
}

TEST(Simulate, UnknownModelOrGradeIsRefused) {
  const Scenario sc = LoadScenario(ScenarioPath("paper_turn"));
  SimulationOptions so;
  so.model = "fancy";
  EXPECT_THROW(Simulate(sc, so), std::invalid_argument);
  so.model = "matched";
  so.imu_grade = "nonsense";
  EXPECT_THROW(Simulate(sc, so), std::invalid_argument);
}

TEST(Simulate, CacheGivesTheSameBytes) {
  const Scenario sc = LoadScenario(ScenarioPath("paper_turn"));
  const VoyageCache cache(sc);
  for (const char* model : {"matched", "realistic"}) {
    SimulationOptions so;
    so.model = model;
    so.seed = 9;
    const Dataset a = Simulate(sc, so), b = Simulate(cache, so);
    ASSERT_EQ(a.imu.size(), b.imu.size());
    for (std::size_t i = 0; i < a.imu.size(); ++i) {
      ASSERT_EQ(a.imu[i].w_b, b.imu[i].w_b);
      ASSERT_EQ(a.imu[i].f_b, b.imu[i].f_b);
    }
    ASSERT_EQ(a.gnss.size(), b.gnss.size());
    EXPECT_EQ(a.gnss.back().pos.lat, b.gnss.back().pos.lat);
  }
}

}  // namespace
}  // namespace seanav::sim
