// The realistic sensor error terms, each on a case with a closed form, and their statistics:
// scale factor on a constant rate, misalignment and vertical coupling on gravity, g-sensitivity,
// quantization, Gauss-Markov and flicker biases (through the Allan deviation), ARW and VRW
// recovered from simulated data, and the GNSS errors (sigma, time constant, outages, outliers,
// latency). Lines "[figure]" are quoted in the closing notes.
#include "seanav/sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seanav/eval/allan.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/sim/provenance.h"
#include "seanav/sim/simulate.h"
#include "seanav_test/numerical.h"

namespace seanav::sim {
namespace {

using eval::AllanCurve;
using eval::AllanParameters;
using eval::OverlappingAllanDeviation;
using eval::ReadAllanParameters;

constexpr double kDt = 0.01;

ImuSample Static(const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  ImuSample s;
  s.w_b = w;
  s.f_b = f;
  return s;
}

// Only one term switched on at a time; noise and biases off, so the output has a closed form.
TEST(RealisticImu, EachTermHasItsClosedForm) {
  const ImuNoiseParams none;
  const Eigen::Vector3d w(0.1, -0.2, 0.3), f(0.5, -0.4, -9.81);
  {  // scale factor on a constant rate and specific force: (1 + dK) x
    RealisticImuParams r;
    r.gyro_scale_sigma = r.accel_scale_sigma = 1e-3;
    RealisticImuErrors e(none, r, kDt, 1);
    const ImuSample m = e.Apply(Static(w, f));
    EXPECT_TRUE(
        test::MatricesNear(m.w_b, w.cwiseProduct(Eigen::Vector3d::Ones() + e.gyro_scale), 1e-15));
    EXPECT_TRUE(
        test::MatricesNear(m.f_b, f.cwiseProduct(Eigen::Vector3d::Ones() + e.accel_scale), 1e-14));
    EXPECT_GT(e.gyro_scale.norm(), 1e-5);
  }
  {  // misalignment on gravity at rest: f_meas = (I + N) f, N off-diagonal
    RealisticImuParams r;
    r.accel_misalignment_sigma = 1e-3;
    RealisticImuErrors e(none, r, kDt, 2);
    const Eigen::Vector3d g(0, 0, -9.81);
    const ImuSample m = e.Apply(Static(Eigen::Vector3d::Zero(), g));
    EXPECT_NEAR(m.f_b(0), e.accel_misalignment(0, 2) * -9.81, 1e-15);
    EXPECT_NEAR(m.f_b(1), e.accel_misalignment(1, 2) * -9.81, 1e-15);
    EXPECT_NEAR(m.f_b(2), -9.81, 1e-15);
    EXPECT_EQ(e.accel_misalignment.diagonal(), Eigen::Vector3d::Zero());
  }
  {  // vertical coupling: the horizontal axes see k_c f_z
    RealisticImuParams r;
    r.accel_vertical_coupling_sigma = 1e-3;
    RealisticImuErrors e(none, r, kDt, 3);
    const ImuSample m = e.Apply(Static(Eigen::Vector3d::Zero(), f));
    EXPECT_NEAR(m.f_b(0) - f(0), e.accel_vertical_coupling(0) * f(2), 1e-15);
    EXPECT_NEAR(m.f_b(1) - f(1), e.accel_vertical_coupling(1) * f(2), 1e-15);
    EXPECT_EQ(m.f_b(2), f(2));
  }
  {  // g-sensitivity: a gyro at rest reads S_g f
    RealisticImuParams r;
    r.gyro_g_sensitivity_sigma = 1e-5;
    RealisticImuErrors e(none, r, kDt, 4);
    const ImuSample m = e.Apply(Static(Eigen::Vector3d::Zero(), f));
    EXPECT_TRUE(test::MatricesNear(m.w_b, e.gyro_g_sensitivity * f, 1e-18));
  }
}

TEST(RealisticImu, QuantizationKeepsTheIntegral) {
  RealisticImuParams r;
  r.gyro_quantization = 1e-5;   // rad
  r.accel_quantization = 1e-4;  // m/s
  RealisticImuErrors e(ImuNoiseParams{}, r, kDt, 5);
  const Eigen::Vector3d w(0.0123, -0.00456, 0.789), f(0.1, 0.2, -9.8);
  Eigen::Vector3d sum_theta = Eigen::Vector3d::Zero(), sum_v = Eigen::Vector3d::Zero();
  for (int k = 1; k <= 1000; ++k) {
    const ImuSample m = e.Apply(Static(w, f));
    const Eigen::Vector3d dtheta = m.w_b * kDt;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(dtheta(i) / 1e-5, std::round(dtheta(i) / 1e-5), 1e-6);
    sum_theta += dtheta;
    sum_v += m.f_b * kDt;
    // The quantized sum never strays more than half an LSB from the true integral.
    ASSERT_LE((sum_theta - w * kDt * k).cwiseAbs().maxCoeff(), 0.5e-5 + 1e-12);
    ASSERT_LE((sum_v - f * kDt * k).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-12);
  }
}

std::vector<double> Axis(const std::vector<Eigen::Vector3d>& v, int i) {
  std::vector<double> x;
  x.reserve(v.size());
  for (const auto& e : v) x.push_back(e(i));
  return x;
}

// A static industrial IMU in the realistic model, 6 h at 100 Hz: the Allan deviation reads back
// the white-noise densities within 3%, follows the closed form sqrt(N^2/T + flicker(T)^2) at
// T = 100 s, and its minimum gives the bias instability of the flicker terms.
TEST(RealisticImu, AllanDeviationRecoversArwVrwAndBiasInstability) {
  const ImuGrade g = ImuGradePreset("industrial");
  RealisticImuParams
      r;  // the bias terms of the grade, the constant errors off (they bias the mean only)
  r.gyro_bias_instability = g.realistic.gyro_bias_instability;
  r.accel_bias_instability = g.realistic.accel_bias_instability;
  ImuNoiseParams n = g.matched;
  n.gyro_bias_rw = n.accel_bias_rw = 0.0;  // the floor is then the flicker terms'
  RealisticImuErrors e(n, r, kDt, 6);
  const int N = 2'160'000;
  std::vector<Eigen::Vector3d> gyro, accel;
  gyro.reserve(N);
  accel.reserve(N);
  for (int k = 0; k < N; ++k) {
    const ImuSample m = e.Apply(Static(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
    gyro.push_back(m.w_b);
    accel.push_back(m.f_b);
  }
  const FlickerBias fg(r.gyro_bias_instability, r.flicker_tau_min, r.flicker_tau_max);
  const FlickerBias fa(r.accel_bias_instability, r.flicker_tau_min, r.flicker_tau_max);
  for (int i = 0; i < 3; ++i) {
    const AllanCurve cg = OverlappingAllanDeviation(Axis(gyro, i), kDt),
                     ca = OverlappingAllanDeviation(Axis(accel, i), kDt);
    const AllanParameters pg = ReadAllanParameters(cg), pa = ReadAllanParameters(ca);
    // The curve at the tau nearest 100 s against the closed form (sampling error there:
    // 1/sqrt(2 (216 - 1)) = 4.8%; bound 4 of them).
    std::size_t j = 0;
    for (std::size_t k = 0; k < cg.tau.size(); ++k)
      if (std::abs(std::log(cg.tau[k] / 100.0)) < std::abs(std::log(cg.tau[j] / 100.0))) j = k;
    const double T = cg.tau[j];
    const double want_g =
        std::sqrt(n.gyro_noise * n.gyro_noise / T + std::pow(fg.AllanDeviation(T), 2));
    const double want_a =
        std::sqrt(n.accel_noise * n.accel_noise / T + std::pow(fa.AllanDeviation(T), 2));
    EXPECT_NEAR(cg.adev[j] / want_g, 1.0, 0.2) << "gyro axis " << i << " at " << T << " s";
    EXPECT_NEAR(ca.adev[j] / want_a, 1.0, 0.2) << "accel axis " << i << " at " << T << " s";
    std::printf(
        "[figure] realistic industrial, axis %d: gyro N %.4e (set %.4e), B %.3e (set %.3e); accel "
        "N %.4e "
        "(set %.4e), B %.3e (set %.3e)\n",
        i, pg.white, n.gyro_noise, pg.bias_instability, r.gyro_bias_instability, pa.white,
        n.accel_noise, pa.bias_instability, r.accel_bias_instability);
    EXPECT_NEAR(pg.white / n.gyro_noise, 1.0, 0.03);
    EXPECT_NEAR(pa.white / n.accel_noise, 1.0, 0.03);
    // Bias instability from the Allan minimum: the closed-form floor is 0.664 B within the
    // +-10% ripple of the Gauss-Markov sum, but the minimum of a noisy curve sits where the
    // clusters are few (at hundreds of s: 10-20% sampling error) and is biased low.
    EXPECT_NEAR(pg.bias_instability / r.gyro_bias_instability, 1.0, 0.4);
    EXPECT_NEAR(pa.bias_instability / r.accel_bias_instability, 1.0, 0.4);
  }
}

TEST(RealisticImu, FlickerFloorInClosedForm) {
  // The calibrated sum of Gauss-Markov terms: its closed-form Allan deviation stays within 25%
  // of 0.664 B across the band, where a single Gauss-Markov term would be a bump.
  const double B = 1e-5;
  const FlickerBias f(B, 2.0, 2000.0);
  double lo = 1e9, hi = 0;
  for (double T = 5.0; T <= 800.0; T *= 1.3) {
    lo = std::min(lo, f.AllanDeviation(T));
    hi = std::max(hi, f.AllanDeviation(T));
  }
  std::printf(
      "[figure] flicker bias, B = 1e-5: Allan deviation between %.3e and %.3e over 5-800 s (0.664 "
      "B = %.3e)\n",
      lo, hi, 0.664 * B);
  EXPECT_GT(lo, 0.75 * 0.664 * B);
  EXPECT_LT(hi, 1.25 * 0.664 * B);
  // A single Gauss-Markov term has no floor: from its peak (~1.89 tau) it halves within a decade.
  const double peak = std::sqrt(GaussMarkovAllanVariance(1.0, 50.0, 95.0));
  EXPECT_LT(std::sqrt(GaussMarkovAllanVariance(1.0, 50.0, 950.0)), peak / 1.9);
}

TEST(RealisticImu, GaussMarkovBiasHasItsSigmaAndTimeConstant) {
  RealisticImuParams r;
  r.gyro_bias_gm = {1e-4, 20.0};
  RealisticImuErrors e(ImuNoiseParams{}, r, kDt, 7);
  const int N =
      2'000'000;  // 20000 s = 1000 tau: sampling error of the variance ~ sqrt(2 * 2 tau / T) = 6%
  const int lag = 2000;  // 20 s = tau
  std::vector<double> x(N);
  for (int k = 0; k < N; ++k) x[static_cast<std::size_t>(k)] = e.Apply(ImuSample{}).w_b(0);
  double s2 = 0, c = 0;
  for (int k = 0; k < N; ++k) s2 += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
  for (int k = 0; k + lag < N; ++k)
    c += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k + lag)];
  const double var = s2 / N, rho = c / (N - lag) / var;
  std::printf(
      "[figure] Gauss-Markov bias: sigma %.4e (set 1e-4), autocorrelation at tau %.3f (theory "
      "%.3f)\n",
      std::sqrt(var), rho, std::exp(-1.0));
  EXPECT_NEAR(std::sqrt(var) / 1e-4, 1.0, 0.1);
  EXPECT_NEAR(rho, std::exp(-1.0), 0.08);
}

// What realistic mode states of a Gauss-Markov bias (StatedBiasInstability): its Allan bump read
// as a floor. Against the Allan deviation of simulated data (consumer's 30 deg/h, 100 s; 24 h at
// 1 Hz, three axes: at the peak, 1.9 tau, 450 clusters, a sampling error of 3.3% per axis).
TEST(RealisticImu, StatedBiasInstabilityReadsTheGaussMarkovPeak) {
  EXPECT_EQ(StatedBiasInstability(2e-5, GaussMarkovParams{}), 2e-5);
  const GaussMarkovParams gm{30.0 * M_PI / 180.0 / 3600.0, 100.0};
  RealisticImuParams r;
  r.gyro_bias_gm = gm;
  const double dt = 1.0;
  RealisticImuErrors e(ImuNoiseParams{}, r, dt, 11);
  const int N = 86'400;
  std::vector<Eigen::Vector3d> gyro(static_cast<std::size_t>(N));
  for (auto& w : gyro) w = e.Apply(ImuSample{}).w_b;
  double peak = 0.0;
  for (int i = 0; i < 3; ++i) {
    const AllanCurve c = OverlappingAllanDeviation(Axis(gyro, i), dt);
    std::size_t j = 0;  // the tau nearest the closed form's peak, 1.894 tau
    for (std::size_t k = 0; k < c.tau.size(); ++k)
      if (std::abs(std::log(c.tau[k] / (1.894 * gm.tau))) <
          std::abs(std::log(c.tau[j] / (1.894 * gm.tau))))
        j = k;
    peak += c.adev[j] / 3.0;
  }
  const double stated = StatedBiasInstability(0.0, gm);
  std::printf(
      "[figure] Gauss-Markov bias 30 deg/h, 100 s: Allan peak %.4e rad/s from data, stated B "
      "%.4e (0.664 B = %.4e); with B = 20 deg/h stated %.2f deg/h\n",
      peak, stated, 0.664 * stated,
      StatedBiasInstability(20.0 * M_PI / 180.0 / 3600.0, gm) * 180.0 / M_PI * 3600.0);
  EXPECT_NEAR(stated / gm.sigma, 0.9298, 1e-3);
  EXPECT_NEAR(peak / (0.664 * stated), 1.0, 0.1);
  EXPECT_NEAR(StatedBiasInstability(3e-5, gm), std::hypot(3e-5, stated), 1e-15);
}

std::string ScenarioPath(const std::string& name) {
  return std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml";
}

TEST(RealisticGnss, CorrelatedErrorOutagesOutliersAndLatency) {
  Scenario sc = LoadScenario(ScenarioPath("coastal"));
  sc.has_waves = false;                                   // only the GNSS matters here
  sc.gnss.sigma_pos = Eigen::Vector3d(0.01, 0.01, 0.01);  // white noise nearly off
  sc.gnss_errors.gm_sigma_pos = Eigen::Vector3d(2.0, 2.0, 3.0);
  sc.gnss_errors.gm_tau_pos = 30.0;
  sc.gnss_errors.outages = {{100.0, 160.0}, {1000.0, 1300.0}};
  const VoyageCache cache(sc);
  SimulationOptions so;
  so.model = "realistic";
  so.truth_rate_hz = 1.0;
  Eigen::Array3d s2 = Eigen::Array3d::Zero();
  double c1 = 0, c0 = 0;
  std::size_t n = 0, inside = 0;
  const int runs = 20;  // 20 runs x 1440 fixes: the GM sigma to ~2%, the lag correlation to ~0.02
  for (int r = 0; r < runs; ++r) {
    so.seed = static_cast<std::uint64_t>(r);
    const Dataset d = Simulate(cache, so);
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    TimeNs t_prev = 0;
    for (const GnssFix& f : d.gnss) {
      const double t = NsToSeconds(f.t - d.info.initial.t);
      inside += (t >= 100 && t < 160) || (t >= 1000 && t < 1300);
      const Eigen::Vector3d e =
          earth::NedDifference(f.pos, eval::TruthAt(d.truth, f.t, d.info.earth).antenna);
      s2 += e.array().square();
      if (t_prev != 0 && f.t - t_prev == kNsPerSecond) {
        c1 += e(0) * prev(0);
        c0 += prev(0) * prev(0);
      }
      prev = e;
      t_prev = f.t;
      ++n;
    }
    EXPECT_EQ(d.gnss.size(), 1800u - 60u - 300u);
  }
  EXPECT_EQ(inside, 0u);
  const Eigen::Array3d sigma = (s2 / static_cast<double>(n)).sqrt();
  const double rho1 = c1 / c0;
  std::printf(
      "[figure] GNSS Gauss-Markov: sigma %.3f %.3f %.3f m (set 2 2 3), lag-1 s correlation %.4f "
      "(theory %.4f)\n",
      sigma(0), sigma(1), sigma(2), rho1, std::exp(-1.0 / 30.0));
  EXPECT_NEAR(sigma(0) / 2.0, 1.0, 0.1);
  EXPECT_NEAR(sigma(2) / 3.0, 1.0, 0.1);
  EXPECT_NEAR(rho1, std::exp(-1.0 / 30.0), 0.01);

  // Outliers: probability 0.05, 50 m: about 5% of the fixes are off by far more than 3 sigma.
  Scenario so2 = sc;
  so2.gnss_errors = GnssErrorParams{};
  so2.gnss_errors.outlier_probability = 0.05;
  so2.gnss_errors.outlier_size = 50.0;
  so2.gnss.sigma_pos = Eigen::Vector3d(1, 1, 1);
  so.seed = 0;
  const Dataset d2 = Simulate(so2, so);
  std::size_t far = 0;
  for (const GnssFix& f : d2.gnss)
    far += earth::NedDifference(f.pos, eval::TruthAt(d2.truth, f.t, d2.info.earth).antenna).norm() >
           8.0;
  const double frac = static_cast<double>(far) / static_cast<double>(d2.gnss.size());
  // P(outlier and |3-D N(0, 50^2)| > 8 m) = 0.05 * 0.996; binomial sd over 1800 fixes 0.5%.
  EXPECT_NEAR(frac, 0.05, 0.02);

  // Latency: a fix stamped t is the antenna at t - 0.2 s.
  Scenario so3 = sc;
  so3.gnss_errors = GnssErrorParams{};
  so3.gnss_errors.latency = 0.2;
  so3.gnss.sigma_pos = Eigen::Vector3d(1e-6, 1e-6, 1e-6);
  so.truth_rate_hz = 10.0;
  const Dataset d3 = Simulate(so3, so);
  const GnssFix& f = d3.gnss[500];
  const double lag_err =
      earth::NedDifference(f.pos, eval::TruthAt(d3.truth, f.t - 200'000'000, d3.info.earth).antenna)
          .norm();
  const double no_lag_err =
      earth::NedDifference(f.pos, eval::TruthAt(d3.truth, f.t, d3.info.earth).antenna).norm();
  EXPECT_LT(lag_err, 1e-4);
  EXPECT_GT(no_lag_err, 1.0);  // 8 m/s x 0.2 s
}

// Outliers of uniform length in a range: the fixes they hit are exactly those that differ from
// the same seed's clean run, by a length inside the range, with a uniform length and an
// isotropic direction; every other draw (IMU rows, the other fixes) is the clean run's.
TEST(RealisticGnss, RangeOutliersArePairedWithTheCleanRun) {
  Scenario clean = LoadScenario(ScenarioPath("coastal"));
  clean.has_waves = false;
  Segment cruise;
  cruise.duration = 1800.0;
  clean.segments = {cruise};
  clean.gnss_errors.gm_sigma_pos = Eigen::Vector3d(0.5, 0.5, 1.0);  // other GNSS draws on
  Scenario dirty = clean;
  dirty.name = "coastal_outliers";
  dirty.seed_name = clean.name;  // the same streams under another name
  dirty.gnss_errors.outlier_probability = 0.1;
  dirty.gnss_errors.outlier_range_min = 30.0;
  dirty.gnss_errors.outlier_range_max = 100.0;
  SimulationOptions so;
  so.model = "realistic";
  so.truth_rate_hz = 1.0;
  so.seed = 3;
  const Dataset a = Simulate(clean, so), b = Simulate(dirty, so);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (std::size_t k = 0; k < a.imu.size(); ++k) {
    ASSERT_EQ(a.imu[k].w_b, b.imu[k].w_b) << k;
    ASSERT_EQ(a.imu[k].f_b, b.imu[k].f_b) << k;
  }
  ASSERT_EQ(a.gnss.size(), b.gnss.size());
  std::size_t hit = 0;
  double sum_len = 0.0;
  Eigen::Vector3d sum_dir = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < a.gnss.size(); ++k) {
    EXPECT_EQ(a.gnss[k].v_n, b.gnss[k].v_n) << k;
    if (a.gnss[k].pos.lat == b.gnss[k].pos.lat && a.gnss[k].pos.lon == b.gnss[k].pos.lon &&
        a.gnss[k].pos.h == b.gnss[k].pos.h)
      continue;
    const Eigen::Vector3d d = earth::NedDifference(b.gnss[k].pos, a.gnss[k].pos);
    EXPECT_GE(d.norm(), 30.0 - 1e-3) << k;
    EXPECT_LE(d.norm(), 100.0 + 1e-3) << k;
    ++hit;
    sum_len += d.norm();
    sum_dir += d.normalized();
  }
  const double n = static_cast<double>(hit);
  // Binomial: p 0.1 over 1800 fixes, sd 0.7%.
  EXPECT_NEAR(n / static_cast<double>(a.gnss.size()), 0.1, 0.025);
  // Uniform on [30, 100]: mean 65, sd 70 / sqrt(12) = 20.2, so the mean of ~180 has sd 1.5.
  EXPECT_NEAR(sum_len / n, 65.0, 5.0);
  // Isotropic: each component of the mean direction has sd 1 / sqrt(3 n) = 0.043.
  EXPECT_LT((sum_dir / n).norm(), 0.2);
  // The record says what was drawn.
  const Provenance p = ReadProvenance(b.info);
  EXPECT_EQ(p.gnss.outlier_range_min, 30.0);
  EXPECT_EQ(p.gnss.outlier_range_max, 100.0);
  EXPECT_EQ(p.gnss.outlier_size, 0.0);
  // Without the shared seed_name the other name draws other errors.
  dirty.seed_name.clear();
  dirty.gnss_errors.outlier_probability = 0.0;
  EXPECT_NE(Simulate(dirty, so).imu[10].w_b, a.imu[10].w_b);
  // One shape at a time.
  dirty.gnss_errors.outlier_size = 5.0;
  EXPECT_NE(dirty.gnss_errors.Validate(), "");
}

}  // namespace
}  // namespace seanav::sim
