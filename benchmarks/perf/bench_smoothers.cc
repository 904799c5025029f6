// Speed of the smoothers (issue 12's targets), one core:
//  - window (10 s, the accuracy runs' settings) on 1 h of 100 Hz IMU and 1 Hz GNSS (coastal
//    twice over): median per-epoch time under 1 ms and 95th percentile under 2.5 ms, for the
//    solve, the marginalization and the covariance together; with the breakdown;
//  - batch: 1 h from an rts start, including preintegration, solve and covariances, under 1 s;
//    how it grows with the voyage's length (1, 4, 24 h);
//  - window over the 24 h `day` voyage: the solver's own state stays constant (the largest
//    window and problem sizes are printed).
// The data sets are simulated once per process, outside the timings.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"
#include "seanav/solvers/smoother.h"

namespace {

using namespace seanav;
using namespace seanav::sim;

Scenario Load(const std::string& name) {
  return LoadScenario(std::string(SEANAV_SOURCE_DATA_DIR) + "/scenarios/" + name + ".yaml");
}

// coastal repeated to about `hours` h (or the day voyage for 24).
const Dataset& Voyage(int hours) {
  static std::map<int, Dataset> cache;
  auto it = cache.find(hours);
  if (it != cache.end()) return it->second;
  Scenario sc = Load(hours >= 24 ? "day" : "coastal");
  if (hours < 24) {
    const std::vector<Segment> once = sc.segments;
    for (int i = 1; i < 2 * hours; ++i)
      sc.segments.insert(sc.segments.end(), once.begin(), once.end());
    sc.name = "coastal_" + std::to_string(hours) + "h";
  }
  SimulationOptions so;
  so.seed = 0;
  return cache.emplace(hours, Simulate(sc, so)).first->second;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// Arguments: hours, linear solver (0 sparse normal Cholesky, 1 dense normal Cholesky, 2 dense
// QR), iteration cap.
void BM_Window(benchmark::State& state) {
  const Dataset& d = Voyage(static_cast<int>(state.range(0)));
  SmootherOptions o;
  o.window_linear_solver = static_cast<SmootherOptions::LinearSolver>(state.range(1));
  o.window_iterations = static_cast<int>(state.range(2));
  WindowReport r;
  for (auto _ : state) {
    Trajectory t = RunWindow(d, o, &r);
    benchmark::DoNotOptimize(t.epochs.data());
  }
  state.counters["epoch_median_ms"] = 1e3 * Quantile(r.epoch_seconds, 0.5);
  state.counters["epoch_p95_ms"] = 1e3 * Quantile(r.epoch_seconds, 0.95);
  state.counters["epoch_max_ms"] = 1e3 * Quantile(r.epoch_seconds, 1.0);
  state.counters["solve_ms"] = 1e3 * Mean(r.solve_seconds);
  state.counters["marg_ms"] = 1e3 * Mean(r.marginalization_seconds);
  state.counters["cov_ms"] = 1e3 * Mean(r.covariance_seconds);
  state.counters["preint_ms"] = 1e3 * Mean(r.preintegration_seconds);
  state.counters["max_states"] = r.max_states;
  state.counters["max_residual_blocks"] = r.max_residual_blocks;
  state.counters["epochs"] = static_cast<double>(r.epoch_seconds.size());
}
BENCHMARK(BM_Window)
    ->Args({1, 0, 3})
    ->Args({1, 0, 1})
    ->Args({1, 0, 2})
    ->Args({1, 1, 3})
    ->Args({1, 2, 3})
    ->Args({24, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_Batch(benchmark::State& state) {
  const Dataset& d = Voyage(static_cast<int>(state.range(0)));
  BatchReport r;
  for (auto _ : state) {
    Trajectory t = RunBatch(d, SmootherOptions{}, &r);
    benchmark::DoNotOptimize(t.epochs.data());
  }
  state.counters["rts_start_s"] = r.start_seconds;
  state.counters["setup_s"] = r.setup_seconds;
  state.counters["solve_s"] = r.solve_seconds;
  state.counters["cov_s"] = r.covariance_seconds;
  state.counters["without_rts_s"] = r.setup_seconds + r.solve_seconds + r.covariance_seconds;
  state.counters["iterations"] = r.iterations;
  state.counters["states"] = r.num_tangent_parameters / 15.0;
}
BENCHMARK(BM_Batch)->Arg(1)->Arg(4)->Arg(24)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
