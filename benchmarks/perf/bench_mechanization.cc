// Cost of one strapdown mechanization step (full WGS-84 model and flat Earth), 100 Hz increments
// of a turning, accelerating vessel. Prints ns per step.
#include <benchmark/benchmark.h>

#include "seanav/core/mechanization.h"
#include "seanav/core/so3.h"

namespace {

using seanav::ImuIncrement;
using seanav::MechanizationOptions;
using seanav::NavState;
using seanav::Strapdown;

void StepBenchmark(benchmark::State& st, bool flat) {
  MechanizationOptions o;
  o.earth.flat_earth = flat;
  o.vertical = seanav::VerticalChannel::kHold;  // a ship at sea level: no runaway height
  NavState s0;
  if (!flat) s0.pos_llh_or_ned = Eigen::Vector3d(0.7, 0.2, 10.0);
  s0.v_n = Eigen::Vector3d(5.0, 3.0, 0.0);
  Strapdown ins(o, s0);
  ImuIncrement inc;
  inc.dt = 10'000'000;
  inc.dtheta = Eigen::Vector3d(1e-4, -2e-4, 5e-4);
  inc.dv = Eigen::Vector3d(0.002, 0.001, -0.098);
  long n = 0;
  for (auto _ : st) {
    inc.dtheta(0) = 1e-4 * ((n++ & 7) - 3.5);  // vary the rate so the coning term is non-zero
    ins.Step(inc);
    benchmark::DoNotOptimize(ins.state());
  }
  st.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_MechanizationStepWgs84(benchmark::State& st) { StepBenchmark(st, false); }
void BM_MechanizationStepFlatEarth(benchmark::State& st) { StepBenchmark(st, true); }
BENCHMARK(BM_MechanizationStepWgs84);
BENCHMARK(BM_MechanizationStepFlatEarth);

}  // namespace

BENCHMARK_MAIN();
