// IMU preintegration on the simulator's own wave motion: the `coastal` voyage (sea state 4, the
// IMU 5.4 m off the rotation centre, full WGS-84), noise-free IMU rows, the residual of every
// 1 s factor at the TRUE states, whitened with the preintegrated covariance of the industrial
// preset. The residual is then the integrator's systematic error alone (the truth's IMU rows are
// exact means over their intervals), in units of the factor's noise. "[figure]" lines are quoted
// in docs/preintegration.md.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/preintegration.h"
#include "seanav/core/so3.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/sensors.h"
#include "seanav/sim/simulate.h"
#include "seanav/sim/truth.h"

namespace seanav {
namespace {

using namespace seanav::sim;

using Eigen::Matrix3d;
using Eigen::Vector3d;

const Scenario& Coastal() {
  static const Scenario sc =
      LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/coastal.yaml");
  return sc;
}

// The voyage's perfect 100 Hz rows (~10 s to build): once per test binary.
const VoyageCache& CoastalCache() {
  static const VoyageCache cache(Coastal());
  return cache;
}

// The smoother state at the truth: r_e, v_e = C_en v_n, q_eb = C_en q_nb, biases zero.
ImuState StateFromTruth(const TruthState& x) {
  const earth::Geodetic g{x.pos_llh_or_ned(0), x.pos_llh_or_ned(1), x.pos_llh_or_ned(2)};
  const Matrix3d C_en = earth::RotationEcefFromNed(g.lat, g.lon);
  ImuState s;
  s.p_w = earth::GeodeticToEcef(g);
  s.v_w = C_en * x.v_n;
  s.q_wb = so3::QuatFromMatrix(Matrix3d(C_en * x.q_nb.toRotationMatrix()));
  return s;
}

// The industrial preset's noise model (what the estimators are told), on the scenario's Earth.
PreintegrationOptions IndustrialOptions() {
  const ImuNoiseParams p = ImuGradePreset("industrial").matched;
  PreintegrationOptions o;
  o.gyro_noise_density = p.gyro_noise;
  o.accel_noise_density = p.accel_noise;
  o.gyro_bias_rw_density = p.gyro_bias_rw;
  o.accel_bias_rw_density = p.accel_bias_rw;
  o.earth = Coastal().earth;
  return o;
}

// The start-of-sample ("GTSAM-style") integrator on the same increments: each sample's force
// rotated by the attitude at the start of its interval, dv += dR dv_k, dp += dv tau +
// dR dv_k tau / 2, dR = dR Exp(dtheta_k). Bias zero, i.e. at the linearization point.
PreintegratedDeltas StartOfSampleDeltas(const Preintegrator& pim) {
  PreintegratedDeltas d = pim.deltas();
  d.dR = Matrix3d::Identity();
  d.dv.setZero();
  d.dp.setZero();
  for (const ImuIncrement& inc : pim.increments()) {
    const double tau = NsToSeconds(inc.dt);
    d.dp += d.dv * tau + d.dR * inc.dv * (0.5 * tau);
    d.dv += d.dR * inc.dv;
    d.dR = d.dR * so3::Exp(inc.dtheta);
  }
  return d;
}

// |S r|^2 with S^T S = Sigma^-1.
double WhitenedSquaredNorm(const Matrix15d& cov, const Vector15d& r) {
  const Eigen::LLT<Matrix15d> llt(cov);
  const Vector15d w = llt.matrixL().solve(r);
  return w.squaredNorm();
}

// Every 1 s factor of the whole voyage at 100 Hz, GNSS-like epochs t0 + n s. The bias part of
// the residual is zero at the true states (biases zero), so |S r|^2 over the 15 elements equals
// that of the 9-element delta part [rotation, velocity, position]; under the noise it would
// average 9 (chi-square, 9 dof). The bound 0.15 is read on the mean over factors of |S r|^2 (the
// factor's systematic contribution to its chi-square), the strictest of the readings; the mean
// squared whitened element (/15 or /9) is printed too.
TEST(PreintegrationWaves, CoastalIndustrialWhitenedResidualAtTruthIsSmall) {
  const VoyageCache& cache = CoastalCache();
  const Truth& truth = cache.truth();
  const std::vector<ImuSample>& rows = cache.perfect_imu();
  const TimeNs dt = cache.dt();
  ASSERT_EQ(dt, kNsPerSecond / 100);
  const long per_factor = kNsPerSecond / dt;
  const long n_factors = static_cast<long>(rows.size()) / per_factor;
  ASSERT_GT(n_factors, 1000);
  const PreintegrationOptions o = IndustrialOptions();

  double sum_ours = 0.0, sum_naive = 0.0, max_ours = 0.0, max_naive = 0.0;
  double sum_rot2 = 0.0, sum_vel2 = 0.0, sum_pos2 = 0.0;
  double sum_sigma_rot = 0.0, sum_sigma_vel = 0.0, sum_sigma_pos = 0.0;
  for (long n = 0; n < n_factors; ++n) {
    const TimeNs ti = truth.t0() + n * kNsPerSecond, tj = ti + kNsPerSecond;
    Preintegrator pim(o);
    for (long k = n * per_factor; k < (n + 1) * per_factor; ++k) {
      const TimeNs t_prev = k == 0 ? truth.t0() : rows[static_cast<std::size_t>(k - 1)].t;
      pim.Integrate(ImuIncrement::FromSample(rows[static_cast<std::size_t>(k)], t_prev));
    }
    ASSERT_EQ(pim.deltas().dt, kNsPerSecond);
    ASSERT_EQ(rows[static_cast<std::size_t>((n + 1) * per_factor - 1)].t, tj);
    const ImuState si = StateFromTruth(cache.At(ti)), sj = StateFromTruth(cache.At(tj));
    const Matrix15d cov = pim.ResidualCovariance();
    const Vector15d r = ImuResidual(pim, si, sj);
    const Vector15d r_naive = ImuResidual(pim, StartOfSampleDeltas(pim), si, sj);
    ASSERT_EQ(r.tail<6>().norm(), 0.0);
    const double c = WhitenedSquaredNorm(cov, r), c_naive = WhitenedSquaredNorm(cov, r_naive);
    sum_ours += c;
    sum_naive += c_naive;
    max_ours = std::max(max_ours, c);
    max_naive = std::max(max_naive, c_naive);
    sum_rot2 += r.segment<3>(0).squaredNorm();
    sum_vel2 += r.segment<3>(3).squaredNorm();
    sum_pos2 += r.segment<3>(6).squaredNorm();
    sum_sigma_rot += std::sqrt(cov.block<3, 3>(0, 0).trace() / 3.0);
    sum_sigma_vel += std::sqrt(cov.block<3, 3>(3, 3).trace() / 3.0);
    sum_sigma_pos += std::sqrt(cov.block<3, 3>(6, 6).trace() / 3.0);
  }
  const double nf = static_cast<double>(n_factors);
  const double mean_ours = sum_ours / nf, mean_naive = sum_naive / nf;
  std::printf(
      "[figure] coastal (sea state 4, IMU 5.4 m off the rotation centre), %ld factors of 1 s at "
      "100 Hz, industrial noise model, residual at the true states\n",
      n_factors);
  std::printf(
      "[figure]   ours: mean |S r|^2 per factor %.3e (per element: /15 %.3e, /9 %.3e), max %.3e\n",
      mean_ours, mean_ours / 15.0, mean_ours / 9.0, max_ours);
  std::printf(
      "[figure]   start-of-sample: mean |S r|^2 per factor %.3e (per element: /15 %.3e, /9 %.3e), "
      "max %.3e; RMS whitened norm %.2f sigma\n",
      mean_naive, mean_naive / 15.0, mean_naive / 9.0, max_naive, std::sqrt(mean_naive));
  std::printf(
      "[figure]   ours, RMS residual: rot %.2e rad, vel %.2e m/s, pos %.2e m; mean 1-sigma per "
      "axis: rot %.2e rad, vel %.2e m/s, pos %.2e m\n",
      std::sqrt(sum_rot2 / nf), std::sqrt(sum_vel2 / nf), std::sqrt(sum_pos2 / nf),
      sum_sigma_rot / nf, sum_sigma_vel / nf, sum_sigma_pos / nf);
  // The bound, on the strictest reading (sum over the elements, not per element).
  EXPECT_LT(mean_ours, 0.15);
  EXPECT_GT(mean_naive, 10.0 * mean_ours);
}

// The convergence order in the sample interval on the same motion, full WGS-84: IMU rows made
// directly from the truth at 50, 100, 200 and 400 Hz over the first 180 s (a head-sea leg and a
// 45 deg turn), every 1 s factor's residual at the true states. E(h) is the RMS over the factors
// of a residual block (or of the whitened 9-vector, with a fixed whitening: the 100 Hz
// covariance of each factor). E(h) also holds a rate-independent floor: the gravitation
// interpolation (~1e-8 m/s, PreintegrationTest.GravityInterpolationErrorIsSmall) and, larger,
// the truth's own neglected terms (truth.h: order |offset| v / R; here its position derivative
// differs from its velocity by ~2.6e-6 m/s RMS), which flattens E(h) for the position at
// 200-400 Hz. The successive differences D(h) = RMS(r(h) - r(h/2)) remove any floor, so the order
// asserted for every block is that of D (the integrator's rate-dependent error), and that of E
// only where there is no floor (rotation: the attitude is analytic); the floor itself, by
// Richardson extrapolation (4 r(h/2) - r(h)) / 3 from 200 and 400 Hz, must be far below the noise.
TEST(PreintegrationWaves, CoastalResidualConvergesAtSecondOrder) {
  // The truth alone (cheap): the rows are made here, the cache's 100 Hz rows are not needed.
  static const Truth truth = MakeTruth(Coastal());
  const PreintegrationOptions o = IndustrialOptions();
  const int rates[4] = {50, 100, 200, 400};
  const long n_factors = 180;
  // res[k][n]: residual of factor n at rate k.
  std::vector<std::vector<Vector15d>> res(
      4, std::vector<Vector15d>(static_cast<std::size_t>(n_factors)));
  std::vector<Eigen::Matrix<double, 9, 9>> Linv(static_cast<std::size_t>(n_factors));
  for (int k = 0; k < 4; ++k) {
    const TimeNs dt = kNsPerSecond / rates[k];
    for (long n = 0; n < n_factors; ++n) {
      const TimeNs ti = truth.t0() + n * kNsPerSecond, tj = ti + kNsPerSecond;
      Preintegrator pim(o);
      for (TimeNs t = ti; t < tj; t += dt)
        pim.Integrate(ImuIncrement::FromSample(truth.MeanImu(t, t + dt), t));
      res[static_cast<std::size_t>(k)][static_cast<std::size_t>(n)] =
          ImuResidual(pim, StateFromTruth(truth.At(ti)), StateFromTruth(truth.At(tj)));
      if (rates[k] == 100) {
        const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(pim.covariance());
        Linv[static_cast<std::size_t>(n)] =
            llt.matrixL().solve(Eigen::Matrix<double, 9, 9>::Identity());
      }
    }
  }
  // Block c in 0..2 (rotation, velocity, position) or 3 (whitened 9-vector).
  auto measure = [&](const Vector15d& r, std::size_t n, int c) {
    return c < 3 ? r.segment<3>(3 * c).squaredNorm() : (Linv[n] * r.head<9>()).squaredNorm();
  };
  const char* names[4] = {"rotation (rad)", "velocity (m/s)", "position (m)", "whitened 9-vector"};
  for (int c = 0; c < 4; ++c) {
    double E[4], D[3], F = 0.0;
    for (int k = 0; k < 4; ++k) {
      double s = 0.0, sd = 0.0;
      for (std::size_t n = 0; n < static_cast<std::size_t>(n_factors); ++n) {
        const std::vector<Vector15d>& rk = res[static_cast<std::size_t>(k)];
        s += measure(rk[n], n, c);
        if (k < 3) sd += measure(rk[n] - res[static_cast<std::size_t>(k + 1)][n], n, c);
        if (k == 3) F += measure((4.0 * rk[n] - res[2][n]) / 3.0, n, c);
      }
      E[k] = std::sqrt(s / static_cast<double>(n_factors));
      if (k < 3) D[k] = std::sqrt(sd / static_cast<double>(n_factors));
    }
    F = std::sqrt(F / static_cast<double>(n_factors));
    const double o1 = std::log2(E[0] / E[1]), o2 = std::log2(E[1] / E[2]),
                 o3 = std::log2(E[2] / E[3]);
    const double d1 = std::log2(D[0] / D[1]), d2 = std::log2(D[1] / D[2]);
    std::printf(
        "[figure] coastal, first %ld s, RMS %s residual at 50/100/200/400 Hz: %.3e / %.3e / %.3e / "
        "%.3e, "
        "order %.2f, %.2f, %.2f; differences 50-100/100-200/200-400 Hz %.3e / %.3e / %.3e, order "
        "%.2f, %.2f; rate-independent floor %.2e\n",
        n_factors, names[c], E[0], E[1], E[2], E[3], o1, o2, o3, D[0], D[1], D[2], d1, d2, F);
    EXPECT_GE(d1, 1.8) << names[c];
    EXPECT_GE(d2, 1.8) << names[c];
    if (c == 0) {
      EXPECT_GE(o1, 1.8) << names[c];
      EXPECT_GE(o2, 1.8) << names[c];
      EXPECT_GE(o3, 1.8) << names[c];
    }
    if (c == 3) {
      EXPECT_LT(F, 0.01);  // the floor, in sigmas of the factor
    }
  }
}

}  // namespace
}  // namespace seanav
