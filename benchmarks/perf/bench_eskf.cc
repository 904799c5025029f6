// Speed of the filters on one hour of 100 Hz IMU data with 1 Hz GNSS (coastal, twice over),
// compute only; reading and writing the data set are timed separately. Target (issue 6): eskf
// at least 10,000 x real time on one core, i.e. 1 h in under 0.36 s (~1 us per IMU sample).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "seanav/core/dataset.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"
#include "seanav/solvers/estimator.h"

namespace {

using namespace seanav;
using namespace seanav::sim;

const Dataset& OneHour() {
  static const Dataset d = [] {
    Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DATA_DIR) + "/scenarios/coastal.yaml");
    const std::vector<Segment> once = sc.segments;
    sc.segments.insert(sc.segments.end(), once.begin(), once.end());
    sc.name = "coastal_1h";
    SimulationOptions so;
    so.seed = 0;
    return Simulate(sc, so);
  }();
  return d;
}

// Per-iteration figures: CPU time per IMU sample ("n" = ns) and seconds per hour of data.
void Report(benchmark::State& state, const Dataset& d) {
  const double samples = static_cast<double>(d.imu.size());
  const double hours = NsToSeconds(d.imu.back().t - d.info.initial.t) / 3600.0;
  state.counters["per_imu_sample"] = benchmark::Counter(
      samples, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["s_per_hour"] = benchmark::Counter(
      hours, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Estimator(benchmark::State& state, const char* name) {
  const Dataset& d = OneHour();
  const auto est = MakeEstimator(name);
  for (auto _ : state) {
    Trajectory t = est->Run(d);
    benchmark::DoNotOptimize(t.epochs.data());
  }
  Report(state, d);
}
BENCHMARK_CAPTURE(BM_Estimator, eskf, "eskf")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Estimator, paper_ekf, "paper_ekf")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Estimator, rts, "rts")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Estimator, ins, "ins")->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_WriteDataset(benchmark::State& state) {
  const Dataset& d = OneHour();
  const std::string dir = (std::filesystem::temp_directory_path() / "seanav_bench_eskf").string();
  for (auto _ : state) WriteDataset(d, dir);
  Report(state, d);
}
BENCHMARK(BM_WriteDataset)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_ReadDataset(benchmark::State& state) {
  const Dataset& d = OneHour();
  const std::string dir = (std::filesystem::temp_directory_path() / "seanav_bench_eskf").string();
  WriteDataset(d, dir);
  for (auto _ : state) {
    Dataset r = ReadDataset(dir);
    benchmark::DoNotOptimize(r.imu.data());
  }
  Report(state, d);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReadDataset)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
