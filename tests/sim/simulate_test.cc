// The simulator: a perfect IMU through the mechanization reproduces the truth; the model-matched
// noise has the statistics it claims; the same seed gives the same data. Lines "[figure]" are
// quoted in the closing notes.
#include "seanav/sim/simulate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/measurement.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/so3.h"
#include "seanav/sim/provenance.h"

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

// imu.realistic_off: a term switched off is neither drawn nor stated; the others are as without
// it. Consumer grade, whose gyro bias has a Gauss-Markov part: off, the stated bias instability
// is the flicker terms' B alone.
TEST(Simulate, RealisticOffRemovesATermFromTheDrawsAndTheStatement) {
  Scenario sc = LoadScenario(ScenarioPath("paper_turn"));
  SimulationOptions so;
  so.model = "realistic";
  so.imu_grade = "consumer";
  const Dataset all = Simulate(sc, so);
  sc.realistic_off = {"scale_factor", "gauss_markov"};
  const Dataset off = Simulate(sc, so);
  const RealisticImuParams r = ImuGradePreset("consumer").realistic;
  EXPECT_EQ(all.info.imu_unmodelled.gyro_scale, r.gyro_scale_sigma);
  EXPECT_EQ(off.info.imu_unmodelled.gyro_scale, 0.0);
  EXPECT_EQ(off.info.imu_unmodelled.accel_scale, 0.0);
  EXPECT_EQ(off.info.imu_unmodelled.accel_misalignment, r.accel_misalignment_sigma);
  EXPECT_GT(all.info.imu_unmodelled.gyro_bias_instability, 1.5 * r.gyro_bias_instability);
  EXPECT_EQ(off.info.imu_unmodelled.gyro_bias_instability, r.gyro_bias_instability);
  const Provenance pa = ReadProvenance(all.info), po = ReadProvenance(off.info);
  EXPECT_GT(pa.drawn.gyro_scale.norm(), 0.0);
  EXPECT_EQ(po.drawn.gyro_scale.norm(), 0.0);
  EXPECT_EQ(po.drawn.accel_scale.norm(), 0.0);
  EXPECT_EQ(po.imu.gyro_bias_gm.sigma, 0.0);
  // The draws after the scale factors keep their values: the misalignment is the same.
  EXPECT_EQ(po.drawn.accel_misalignment, pa.drawn.accel_misalignment);
  sc.realistic_off = {"tides"};
  try {
    (void)Simulate(sc, so);
    ADD_FAILURE() << "an unknown term was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: scale_factor"), std::string::npos) << e.what();
  }
}

// The scenario key: names read from the file, an unknown one refused with the file and line.
TEST(Simulate, RealisticOffIsReadFromTheScenarioFile) {
  std::ifstream in(ScenarioPath("paper_turn"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string base = text.str();
  const std::string line = "imu: {rate_hz: 100}";
  ASSERT_NE(base.find(line), std::string::npos);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("seanav_realistic_off_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  const auto with = [&](const std::string& imu) {
    std::string s = base;
    s.replace(s.find(line), line.size(), imu);
    std::ofstream(path) << s;
  };
  with("imu: {rate_hz: 100, realistic_off: [gauss_markov, quantization]}");
  EXPECT_EQ(LoadScenario(path).realistic_off,
            (std::vector<std::string>{"gauss_markov", "quantization"}));
  with("imu: {rate_hz: 100, realistic_off: [gauss_markov, tides]}");
  try {
    (void)LoadScenario(path);
    ADD_FAILURE() << "an unknown term was accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":13"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown realistic term 'tides'"), std::string::npos) << m;
  }
  std::filesystem::remove(path);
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
// Rows of the data set the simulator wrote before it was made 7 times faster (commit 24fdf39:
// coastal, seed 0, matched, industrial; data/baselines/simulator/). The same noise is drawn, so
// the rows differ by the perfect IMU's change alone. Everywhere but the rows that straddle the
// end of a turn's ramp (the old quadrature straddled the yaw acceleration's kink there, and was
// off by up to 2e-6 m/s^2) the rows agree to 2e-10 rad/s and 1e-8 m/s^2; the truth to 1e-6 m,
// 1e-9 m/s and 1e-9 in the quaternion.
TEST(Simulate, MatchesTheRowsWrittenBeforeTheSpeedUp) {
  const Scenario sc = LoadScenario(ScenarioPath("coastal"));
  const Dataset d = Simulate(sc, SimulationOptions{});
  const std::string dir = std::string(SEANAV_SOURCE_DIR) + "/data/baselines/simulator/";
  const Voyage voyage = sc.MakeVoyage();
  const std::vector<double>& kinks = voyage.boundaries();
  const auto straddles_kink = [&](double t) {
    for (double b : kinks)
      if (b > t - 0.01 + 1e-9 && b < t - 1e-9) return true;
    return false;
  };
  CsvReader imu(dir + "coastal_s0_imu.csv", {"t_s", "gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s",
                                             "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2"});
  double max_w = 0.0, max_f = 0.0, max_kink = 0.0;
  int rows = 0, kink_rows = 0;
  while (imu.Next()) {
    const double t = imu.Number(0);
    const std::size_t k = static_cast<std::size_t>(std::llround(t * 100.0)) - 1;
    ASSERT_LT(k, d.imu.size());
    const ImuSample& s = d.imu[k];
    ASSERT_NEAR(NsToSeconds(s.t - d.info.initial.t), t, 1e-9);
    double dw = 0.0, df = 0.0;
    for (int i = 0; i < 3; ++i) {
      dw = std::max(dw, std::abs(s.w_b(i) - imu.Number(1 + i)));
      df = std::max(df, std::abs(s.f_b(i) - imu.Number(4 + i)));
    }
    if (straddles_kink(t)) {
      max_kink = std::max(max_kink, df);
      ++kink_rows;
      EXPECT_LT(df, 1e-5) << "t " << t;
    } else {
      max_w = std::max(max_w, dw);
      max_f = std::max(max_f, df);
      EXPECT_LT(dw, 2e-10) << "t " << t;
      EXPECT_LT(df, 1e-8) << "t " << t;
    }
    ++rows;
  }
  EXPECT_EQ(kink_rows, 5);
  CsvReader truth(dir + "coastal_s0_truth.csv",
                  {"t_s",       "lat_deg",    "lon_deg",     "h_m",         "vn_m_s",
                   "ve_m_s",    "vd_m_s",     "qw",          "qx",          "qy",
                   "qz",        "bg_x_rad_s", "bg_y_rad_s",  "bg_z_rad_s",  "ba_x_m_s2",
                   "ba_y_m_s2", "ba_z_m_s2",  "ant_lat_deg", "ant_lon_deg", "ant_h_m"});
  double max_p = 0.0, max_v = 0.0, max_q = 0.0;
  int truth_rows = 0;
  while (truth.Next()) {
    const TimeNs t = d.info.initial.t + truth.Time(0);
    const auto it = std::find_if(d.truth.begin(), d.truth.end(),
                                 [&](const TruthRecord& r) { return r.t == t; });
    ASSERT_NE(it, d.truth.end()) << truth.Number(0);
    const double lat = truth.Number(1) * M_PI / 180.0, lon = truth.Number(2) * M_PI / 180.0;
    const Eigen::Vector3d dp((it->pos.lat - lat) * 6.4e6,
                             (it->pos.lon - lon) * 6.4e6 * std::cos(lat),
                             it->pos.h - truth.Number(3));
    max_p = std::max(max_p, dp.cwiseAbs().maxCoeff());
    for (int i = 0; i < 3; ++i) max_v = std::max(max_v, std::abs(it->v_n(i) - truth.Number(4 + i)));
    const Eigen::Vector4d q(truth.Number(7), truth.Number(8), truth.Number(9), truth.Number(10));
    const Eigen::Vector4d q_new(it->q_nb.w(), it->q_nb.x(), it->q_nb.y(), it->q_nb.z());
    max_q = std::max(
        max_q, std::min((q - q_new).cwiseAbs().maxCoeff(), (q + q_new).cwiseAbs().maxCoeff()));
    ++truth_rows;
  }
  std::printf(
      "[figure] coastal before/after the speed-up, %d IMU rows: %.2e rad/s, %.2e m/s^2 "
      "(%d rows at ramp ends: %.2e m/s^2); %d truth rows: %.2e m, %.2e m/s, %.2e\n",
      rows, max_w, max_f, kink_rows, max_kink, truth_rows, max_p, max_v, max_q);
  EXPECT_GT(rows, 700);
  EXPECT_GT(truth_rows, 150);
  EXPECT_LT(max_p, 1e-6);
  EXPECT_LT(max_v, 1e-9);
  EXPECT_LT(max_q, 1e-9);
}

}  // namespace seanav::sim

namespace seanav::sim {
namespace {

// A heading kind defined here (yaw in the flat NED plane, rad): its innovation wraps to
// (-pi, pi], and so does its retraction. `naive` keeps the default z = h + delta, to show the
// check that a kind's Innovation inverts its Retract is not what would catch a z out of range.
struct TestHeading : MeasurementFunctor<1> {
  template <typename T>
  Eigen::Matrix<T, 1, 1> Predict(const StateView<T>& x, const MeasurementContext&) const {
    using std::atan2;
    return Eigen::Matrix<T, 1, 1>(atan2(x.R_wb(1, 0), x.R_wb(0, 0)));
  }
  template <typename T>
  Eigen::Matrix<T, 1, 1> Innovation(const Eigen::Matrix<double, 1, 1>& z,
                                    const Eigen::Matrix<T, 1, 1>& h,
                                    const MeasurementContext&) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    const T d = T(z(0)) - h(0);
    return Eigen::Matrix<T, 1, 1>(atan2(sin(d), cos(d)));
  }
  Eigen::Matrix<double, 1, 1> Retract(const Eigen::Matrix<double, 1, 1>& h,
                                      const Eigen::Matrix<double, 1, 1>& delta) const {
    return Eigen::Matrix<double, 1, 1>(so3::WrapAngle(h(0) + delta(0)));
  }
};

// The same h, an innovation that does not wrap and a retraction that does: inconsistent.
struct BrokenHeading : TestHeading {
  template <typename T>
  Eigen::Matrix<T, 1, 1> Innovation(const Eigen::Matrix<double, 1, 1>& z,
                                    const Eigen::Matrix<T, 1, 1>& h,
                                    const MeasurementContext&) const {
    return Eigen::Matrix<T, 1, 1>(T(z(0)) - h(0));
  }
};

const bool kHeadingsRegistered = [] {
  RegisterMeasurementKind<TestHeading>("test_heading", "yaw in the flat NED plane (rad), wrapped",
                                       {"heading_rad"});
  RegisterMeasurementKind<BrokenHeading>(
      "test_heading_broken", "a retraction its innovation does not invert", {"heading_rad"});
  return true;
}();

// The simulator adds a series' noise through the kind's own retraction. A heading due south
// (180 deg, where the wrap is) with 0.3 rad of noise: before, half the rows came out past
// +-180 deg (z = h + noise). Now every row is within (-pi, pi], and the innovations at the truth
// are the noise drawn: mean ~0 and their sigma within 5% over about 150 rows.
TEST(Simulate, ASeriesNoiseGoesThroughTheKindsRetraction) {
  ASSERT_TRUE(kHeadingsRegistered);
  Scenario sc = LoadScenario(ScenarioPath("paper_turn"));
  sc.initial_heading = M_PI;
  SimulatedSeries h;
  h.kind = "test_heading";
  h.rate_hz = 1.0;
  h.sigma = {0.3};
  sc.measurements.push_back(h);
  const Dataset d = Simulate(sc, SimulationOptions{});
  ASSERT_EQ(d.series.size(), 1u);
  const AutoDiffMeasurementModel<TestHeading> model("test_heading", {"heading_rad"});
  int near_south = 0, n = 0;
  double sum = 0.0, sum2 = 0.0;
  std::size_t j = 0;
  for (const Measurement& m : d.series[0].rows) {
    ASSERT_LE(std::abs(m.z(0)), M_PI) << "t = " << NsToSeconds(m.t);
    while (j + 1 < d.truth.size() && d.truth[j + 1].t <= m.t) ++j;
    if (d.truth[j].t != m.t) continue;  // the truth at 10 Hz: rows on its stamps
    const Eigen::Matrix3d C = d.truth[j].q_nb.toRotationMatrix();
    const double yaw = std::atan2(C(1, 0), C(0, 0));
    if (std::abs(std::abs(yaw) - M_PI) < 0.5) ++near_south;
    const double y = std::remainder(m.z(0) - yaw, 2.0 * M_PI);
    sum += y;
    sum2 += y * y;
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_GT(near_south, n / 3);  // the wrap is exercised
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * 0.3 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.3, 0.3 * 3.0 / std::sqrt(2.0 * n));
  std::printf(
      "[figure] wrapped heading series: %d rows, %d near 180 deg, noise mean %.4f sigma %.4f rad\n",
      n, near_south, mean, sigma);

  // A kind whose Innovation does not invert its Retract is refused, naming it.
  sc.measurements.back().kind = "test_heading_broken";
  try {
    (void)Simulate(sc, SimulationOptions{});
    ADD_FAILURE() << "an inconsistent kind was simulated";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'test_heading_broken'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seanav::sim
