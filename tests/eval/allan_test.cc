// The overlapping Allan deviation against closed forms (white noise, linear drift, sinusoid:
// IEEE Std 952-1997 Annex C; El-Sheimy, Hou, Niu, IEEE TIM 57(1) 2008), against a brute-force
// estimator, and the read-off of N, K, B from signals synthesized here with seanav::sim::Rng.
#include "seanav/eval/allan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "seanav/sim/random.h"

namespace seanav::eval {
namespace {

using namespace seanav::sim;

constexpr double kDt = 0.01;            // 100 Hz
constexpr std::size_t kHour = 360'000;  // 1 h of samples

// White noise of density n (rate/sqrt(Hz)) as interval means: sigma n / sqrt(dt) per sample.
std::vector<double> White(double n, std::size_t count, std::uint64_t seed) {
  Rng r(seed);
  std::vector<double> y(count);
  for (double& v : y) v = n / std::sqrt(kDt) * r.Normal();
  return y;
}

// Brute force: explicit cluster means, then the overlapping differences (an independent
// implementation of the definition, O(M m)).
double BruteForceAvar(const std::vector<double>& y, std::int64_t m) {
  const std::int64_t M = static_cast<std::int64_t>(y.size());
  std::vector<double> mean(static_cast<std::size_t>(M - m + 1));
  for (std::int64_t k = 0; k + m <= M; ++k) {
    double s = 0;
    for (std::int64_t j = 0; j < m; ++j) s += y[static_cast<std::size_t>(k + j)];
    mean[static_cast<std::size_t>(k)] = s / static_cast<double>(m);
  }
  double s = 0;
  std::int64_t n = 0;
  for (std::int64_t k = 0; k + 2 * m <= M; ++k, ++n) {
    const double d = mean[static_cast<std::size_t>(k + m)] - mean[static_cast<std::size_t>(k)];
    s += d * d;
  }
  return s / (2.0 * static_cast<double>(n));
}

TEST(Allan, MatchesBruteForceDefinition) {
  const std::vector<double> y = White(1e-3, 3000, 11);
  std::vector<double> z = y;
  for (std::size_t k = 0; k < z.size(); ++k)
    z[k] += 9.81 + 1e-4 * static_cast<double>(k);  // offset, drift
  const AllanCurve c = OverlappingAllanDeviation(z, kDt);
  ASSERT_GE(c.m.size(), 15u);
  EXPECT_EQ(c.m.front(), 1);
  EXPECT_LE(c.m.back(), 3000 / 9);
  for (std::size_t i = 0; i < c.m.size(); ++i) {
    const double ref = BruteForceAvar(z, c.m[i]);
    EXPECT_NEAR(c.adev[i] * c.adev[i], ref, 1e-9 * ref) << "m = " << c.m[i];
    EXPECT_DOUBLE_EQ(c.tau[i], static_cast<double>(c.m[i]) * kDt);
    if (i > 0) {
      EXPECT_GT(c.m[i], c.m[i - 1]);
    }
  }
  // About 10 points per decade from m = 1 to M / 9 = 333: log10(333) = 2.5 decades.
  EXPECT_NEAR(static_cast<double>(c.m.size()), 2.5 * 10, 6);
}

TEST(Allan, WhiteNoiseFollowsNSquaredOverTauAndGivesN) {
  const double n = 4.36e-5;  // rad/s/sqrt(Hz): 0.15 deg/sqrt(h)
  const AllanCurve c = OverlappingAllanDeviation(White(n, kHour, 1), kDt);
  // Closed form sigma^2 = N^2 / tau at every tau, within 4 sampling sigmas of each point.
  for (std::size_t i = 0; i < c.tau.size(); ++i)
    EXPECT_NEAR(c.adev[i], n / std::sqrt(c.tau[i]),
                4 * c.RelativeError(i) * n / std::sqrt(c.tau[i]))
        << "tau = " << c.tau[i];
  const AllanParameters p = ReadAllanParameters(c);
  ASSERT_TRUE(p.white_identified);
  std::printf("white noise: N / N_set = %.4f, K bound %.3g\n", p.white / n, p.rate_rw);
  EXPECT_NEAR(p.white / n, 1.0, 0.03);
  EXPECT_DOUBLE_EQ(p.white_tau_min, kDt);
  // No bias instability, no rate random walk: the curve falls to its end.
  EXPECT_FALSE(p.bias_identified);
  EXPECT_FALSE(p.rate_rw_identified);
  EXPECT_GT(p.rate_rw, 0.0);  // an upper bound only
  EXPECT_FALSE(p.constant);
}

TEST(Allan, WhiteNoisePlusRateRandomWalkGivesK) {
  // N as above; K chosen so the -1/2 and +1/2 lines cross at tau_c = sqrt(3) N / K = 5 s, well
  // inside the hour (max tau 400 s). Sampling error: the +1/2 fit takes the points with slope
  // within 0.1 of +1/2, i.e. tau >= ~3 tau_c = 15 s, weighted by 2 (M/m - 1); at 15 s the
  // relative error of one point is 1/sqrt(2 (240 - 1)) = 4.6%, at 50 s 8%, and the weighted
  // (correlated) average has about the error of its best points, ~5-8% (for a random walk the
  // estimator's equivalent degrees of freedom are close to M/m, the same as white noise). The
  // points nearest the crossing sit up to sqrt(1 + 1/9) - 1 = 5% above the K line. So 20% is
  // 2-3 sigma plus the bias; the seed is fixed, the test deterministic.
  const double n = 4.36e-5, tau_c = 5.0;
  const double k = std::sqrt(3.0) * n / tau_c;  // rad/s/sqrt(s)
  std::vector<double> y = White(n, kHour, 2);
  Rng r(3);
  double b = 0.0;
  for (double& v : y) {
    b += k * std::sqrt(kDt) * r.Normal();
    v += b;
  }
  const AllanParameters p = ReadAllanParameters(OverlappingAllanDeviation(y, kDt));
  ASSERT_TRUE(p.white_identified);
  ASSERT_TRUE(p.rate_rw_identified);
  std::printf("white + RRW: N / N_set = %.4f, K / K_set = %.4f (fit %.3g-%.3g s), tau_min %.3g s\n",
              p.white / n, p.rate_rw / k, p.rate_rw_tau_min, p.rate_rw_tau_max, p.tau_min);
  EXPECT_NEAR(p.white / n, 1.0, 0.05);
  EXPECT_NEAR(p.rate_rw / k, 1.0, 0.20);
  EXPECT_GE(p.rate_rw_tau_min, 2 * tau_c);
  // The minimum is at the crossing, sqrt(2) above either line there.
  EXPECT_NEAR(p.tau_min, tau_c, 0.5 * tau_c);
}

// Allan variance of a first-order Gauss-Markov process of stationary sigma q and correlation
// time T (El-Sheimy et al. 2008, Sec. III; IEEE 952 Annex C):
//   sigma^2(tau) = (q^2 T / tau) [2 - (T / tau)(3 - 4 exp(-tau/T) + exp(-2 tau/T))]
// which tends to K^2 tau / 3 (K^2 = 2 q^2 / T) for tau << T and to 2 q^2 T / tau for tau >> T.
double GaussMarkovAvar(double tau, double q, double T) {
  const double x = tau / T;
  return q * q * T / tau * (2.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / x);
}

TEST(Allan, GaussMarkovSumGivesFlatBiasInstability) {
  // Nine Gauss-Markov processes of equal sigma q with time constants 0.1 s ... 1000 s, half a
  // decade apart: equal power per decade of frequency, so a flat (flicker-like) Allan deviation
  // of ~1.06-1.09 q over the middle decades. A white noise (0.5 q sqrt(s)) hides the rising edge
  // below ~1 s and a rate random walk (0.184 q / sqrt(s), equal to the flat level at 100 s)
  // lifts the long end, so the curve is white -> flat -> +1/2 as a real gyro's: its minimum,
  // ~1.13 q near 4 s, lies in the flat region where a point's sampling error is ~4%.
  const double q = 3e-5;       // rad/s
  const double n = 0.5 * q;    // rad/s/sqrt(Hz)
  const double k = 0.184 * q;  // rad/s/sqrt(s)
  std::vector<double> T;
  for (int j = -2; j <= 6; ++j) T.push_back(std::pow(10.0, j / 2.0));
  std::vector<double> y = White(n, kHour, 4);
  Rng r(5);
  double b = 0.0;
  for (double& v : y) {
    b += k * std::sqrt(kDt) * r.Normal();
    v += b;
  }
  for (double tj : T) {
    const double phi = std::exp(-kDt / tj), s = q * std::sqrt(1.0 - phi * phi);
    double x = q * r.Normal();  // stationary start
    for (double& v : y) {
      x = phi * x + s * r.Normal();
      v += x;
    }
  }
  const AllanCurve c = OverlappingAllanDeviation(y, kDt);
  const AllanParameters p = ReadAllanParameters(c);
  // The designed flat level: the minimum of the closed-form curve over the same taus.
  double design_min = std::numeric_limits<double>::infinity(), design_tau = 0;
  for (double tau : c.tau) {
    double avar = n * n / tau + k * k * tau / 3.0;
    for (double tj : T) avar += GaussMarkovAvar(tau, q, tj);
    if (std::sqrt(avar) < design_min) {
      design_min = std::sqrt(avar);
      design_tau = tau;
    }
  }
  const double b_design = design_min / BiasInstabilityFactor();
  std::printf(
      "Gauss-Markov sum: B / B_design = %.4f (B_design %.4g rad/s = %.3g q / 0.664 at %.3g s; read "
      "at %.3g s), "
      "N / N_set = %.4f\n",
      p.bias_instability / b_design, b_design, design_min / q, design_tau, p.tau_min, p.white / n);
  EXPECT_NEAR(BiasInstabilityFactor(), 0.6643, 1e-4);
  ASSERT_TRUE(p.bias_identified);
  // Sampling: the minimum of ~10 points of 3-8% error each in the flat region is biased low by
  // about one point's error; 25% is several of those.
  EXPECT_NEAR(p.bias_instability / b_design, 1.0, 0.25);
  EXPECT_GT(p.tau_min, 0.5);
  EXPECT_LT(p.tau_min, 100.0);
  ASSERT_TRUE(p.white_identified);
  EXPECT_NEAR(p.white / n, 1.0, 0.10);
}

TEST(Allan, LinearDriftIsRSquaredTauSquaredOverTwo) {
  // A rate R t sampled as interval means R (k + 1/2) dt: every pair of adjacent cluster means
  // differs by exactly R tau, so sigma^2 = R^2 tau^2 / 2 (IEEE 952 Annex C, rate ramp).
  const double rr = 2e-6;  // rad/s^2
  std::vector<double> y(20'000);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 0.3 + rr * (static_cast<double>(k) + 0.5) * kDt;
  const AllanCurve c = OverlappingAllanDeviation(y, kDt);
  for (std::size_t i = 0; i < c.tau.size(); ++i) {
    const double ref = rr * c.tau[i] / std::sqrt(2.0);
    EXPECT_NEAR(c.adev[i], ref, 1e-7 * ref) << "tau = " << c.tau[i];
  }
}

TEST(Allan, SinusoidMatchesClosedForm) {
  // Rate W0 sin(2 pi f0 t): sigma^2 = W0^2 (sin^2(pi f0 tau) / (pi f0 tau))^2 (IEEE 952 Annex C;
  // El-Sheimy et al. 2008, Sec. III). Samples are the exact interval means; the record is 180
  // periods, so the phase average of the estimator departs from the closed form by ~1e-3 W0^2.
  const double w0 = 1e-3, f0 = 0.05, w = 2 * M_PI * f0;
  std::vector<double> y(kHour);
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double t0 = static_cast<double>(k) * kDt, t1 = t0 + kDt;
    y[k] = w0 * (std::cos(w * t0) - std::cos(w * t1)) / (w * kDt);
  }
  const AllanCurve c = OverlappingAllanDeviation(y, kDt);
  double peak = 0;
  for (std::size_t i = 0; i < c.tau.size(); ++i) {
    const double x = M_PI * f0 * c.tau[i];
    const double ref = w0 * w0 * std::pow(std::sin(x) * std::sin(x) / x, 2);
    EXPECT_NEAR(c.adev[i] * c.adev[i], ref, 0.01 * ref + 3e-3 * w0 * w0) << "tau = " << c.tau[i];
    peak = std::max(peak, c.adev[i]);
  }
  EXPECT_NEAR(peak / w0, 0.7246, 0.02);  // max of sin^2(x)/x is 0.7246 at x = 1.1656
}

TEST(Allan, RejectsShortNonFiniteAndBadInterval) {
  EXPECT_THROW(OverlappingAllanDeviation(std::vector<double>(17, 1.0), kDt), std::invalid_argument);
  try {
    OverlappingAllanDeviation(std::vector<double>(10, 1.0), kDt);
    FAIL() << "10 samples accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
  std::vector<double> y(1000, 1.0);
  y[5] = std::numeric_limits<double>::quiet_NaN();
  try {
    OverlappingAllanDeviation(y, kDt);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OverlappingAllanDeviation(std::vector<double>(1000, 1.0), 0.0),
               std::invalid_argument);
  AllanOptions bad;
  bad.points_per_decade = 0;
  EXPECT_FALSE(bad.Validate().empty());
  EXPECT_THROW(OverlappingAllanDeviation(std::vector<double>(1000, 1.0), kDt, bad),
               std::invalid_argument);
}

TEST(Allan, ConstantSeriesGivesZeros) {
  const AllanCurve c = OverlappingAllanDeviation(std::vector<double>(5000, 9.80665), kDt);
  for (double a : c.adev) EXPECT_EQ(a, 0.0);
  const AllanParameters p = ReadAllanParameters(c);
  EXPECT_TRUE(p.constant);
  EXPECT_EQ(p.white, 0.0);
  EXPECT_EQ(p.rate_rw, 0.0);
  EXPECT_EQ(p.bias_instability, 0.0);
}

}  // namespace
}  // namespace seanav::eval
