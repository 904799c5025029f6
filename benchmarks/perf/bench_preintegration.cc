// Cost of one preintegration step (100 Hz increments of a vessel in waves, covariance and bias
// Jacobians included) and of one ImuFactor evaluation with all ten Jacobian blocks (1 s factor,
// WGS-84 with the J2 or the numerical gravitation gradient, and flat Earth). Prints ns per call.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/preintegration.h"
#include "seanav/core/so3.h"
#include "seanav/factors/imu_factor.h"

namespace {

using seanav::ImuIncrement;
using seanav::ImuState;
using seanav::PreintegrationOptions;
using seanav::Preintegrator;

ImuIncrement WaveIncrement(int k) {
  const double t = 0.01 * k;
  ImuIncrement inc;
  inc.dt = 10'000'000;
  inc.dtheta = 0.01 * Eigen::Vector3d(0.2 * std::sin(1.3 * t), 0.1 * std::cos(0.9 * t), 0.02);
  inc.dv = 0.01 * Eigen::Vector3d(0.3 * std::cos(t), 0.5 * std::sin(0.8 * t),
                                  -9.8 + 0.2 * std::sin(0.9 * t));
  return inc;
}

void BM_PreintegrationStep(benchmark::State& st) {
  Preintegrator pim(PreintegrationOptions{});
  std::vector<ImuIncrement> incs;
  for (int k = 0; k < 100; ++k) incs.push_back(WaveIncrement(k));
  int k = 0;
  for (auto _ : st) {
    pim.Integrate(incs[k]);
    if (++k == 100) {  // a 1 s factor's worth, then start again (Reset is amortized over 100)
      k = 0;
      pim.Reset(seanav::ImuBias{});
    }
    benchmark::DoNotOptimize(pim.deltas());
  }
  st.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PreintegrationStep);

void FactorBenchmark(benchmark::State& st, const PreintegrationOptions& o, bool jacobians) {
  Preintegrator pim(o);
  for (int k = 0; k < 100; ++k) pim.Integrate(WaveIncrement(k));
  std::unique_ptr<seanav::factors::ImuFactor> f(seanav::factors::ImuFactor::Create(pim));
  ImuState si;
  si.p_w = o.earth.flat_earth
               ? Eigen::Vector3d(100, 200, -3)
               : seanav::earth::GeodeticToEcef(seanav::earth::Geodetic{0.7, 0.2, 10.0});
  si.q_wb = seanav::so3::QuatFromEuler(0.3, 0.02, -0.05);
  si.v_w = Eigen::Vector3d(5, 2, 0);
  ImuState sj = seanav::PredictState(pim, si);
  sj.p_w += Eigen::Vector3d(0.1, -0.1, 0.05);
  std::array<std::array<double, 4>, 10> blocks{};
  auto put = [&](const ImuState& s, int o0) {
    Eigen::Map<Eigen::Vector3d>(blocks[o0].data()) = s.p_w;
    Eigen::Map<Eigen::Vector4d>(blocks[o0 + 1].data()) = s.q_wb.coeffs();
    Eigen::Map<Eigen::Vector3d>(blocks[o0 + 2].data()) = s.v_w;
    Eigen::Map<Eigen::Vector3d>(blocks[o0 + 3].data()) = s.bias.gyro;
    Eigen::Map<Eigen::Vector3d>(blocks[o0 + 4].data()) = s.bias.accel;
  };
  put(si, 0);
  put(sj, 5);
  std::array<const double*, 10> params;
  for (int i = 0; i < 10; ++i) params[i] = blocks[i].data();
  std::array<double, 15> residuals;
  std::array<std::array<double, 15 * 4>, 10> jac;
  std::array<double*, 10> jac_ptr;
  for (int i = 0; i < 10; ++i) jac_ptr[i] = jac[i].data();
  for (auto _ : st) {
    f->Evaluate(params.data(), residuals.data(), jacobians ? jac_ptr.data() : nullptr);
    benchmark::DoNotOptimize(residuals);
    benchmark::DoNotOptimize(jac);
  }
  st.counters["ns_per_eval"] =
      benchmark::Counter(static_cast<double>(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ImuFactorEvaluateWgs84J2(benchmark::State& st) {
  FactorBenchmark(st, PreintegrationOptions{}, true);
}
void BM_ImuFactorEvaluateWgs84NumericalGradient(benchmark::State& st) {
  PreintegrationOptions o;
  o.gravity_gradient = seanav::GravityGradient::kNumerical;
  FactorBenchmark(st, o, true);
}
void BM_ImuFactorEvaluateFlatEarth(benchmark::State& st) {
  PreintegrationOptions o;
  o.earth.flat_earth = true;
  FactorBenchmark(st, o, true);
}
void BM_ImuFactorResidualOnlyWgs84(benchmark::State& st) {
  FactorBenchmark(st, PreintegrationOptions{}, false);
}
BENCHMARK(BM_ImuFactorEvaluateWgs84J2);
BENCHMARK(BM_ImuFactorEvaluateWgs84NumericalGradient);
BENCHMARK(BM_ImuFactorEvaluateFlatEarth);
BENCHMARK(BM_ImuFactorResidualOnlyWgs84);

}  // namespace

BENCHMARK_MAIN();
