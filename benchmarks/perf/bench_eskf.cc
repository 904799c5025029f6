// Speed of the filters on one hour of 100 Hz IMU data with 1 Hz GNSS (coastal, twice over),
// compute only; reading and writing the data set are timed separately; the filter's propagation
// and update alone. Target (issue 6): eskf
// at least 10,000 x real time on one core, i.e. 1 h in under 0.36 s (~1 us per IMU sample).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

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

// The filter's hot paths alone (issue 13's micro-benchmarks): one IMU increment propagated
// (the state at every increment, the covariance every covariance_interval, as configured), and
// one GNSS position update (3 dof: innovation, gate, gain, Joseph covariance update, injection).
ErrorStateFilter MakeFilter(const Dataset& d) {
  FilterOptions o = EskfOptions();
  o.noise = d.info.imu_noise;
  o.noise_from_dataset = false;
  NominalState x0;
  ErrorCovariance P0;
  InitialFromDataset(d, d.info.earth, &x0, &P0);
  return ErrorStateFilter(o, d.info.earth, x0, P0);
}

void BM_EskfPropagate(benchmark::State& state) {
  const Dataset& d = OneHour();
  std::vector<ImuIncrement> incs;
  for (std::size_t k = 1; k < 10001; ++k)
    incs.push_back(ImuIncrement::FromSample(d.imu[k], d.imu[k - 1].t));
  ErrorStateFilter f = MakeFilter(d);
  std::size_t k = 0;
  for (auto _ : state) {
    f.Propagate(incs[k]);
    k = (k + 1) % incs.size();
  }
  benchmark::DoNotOptimize(f.P().data());
}
BENCHMARK(BM_EskfPropagate);

void BM_EskfGnssPositionUpdate(benchmark::State& state) {
  const Dataset& d = OneHour();
  ErrorStateFilter f = MakeFilter(d);
  std::vector<std::unique_ptr<MeasurementModel>> models;
  const std::vector<ScheduledMeasurement> meas =
      ScheduleMeasurements(d, EskfOptions(), f.earth(), &models);
  const ScheduledMeasurement* first = nullptr;
  for (const ScheduledMeasurement& m : meas)
    if (m.model->kind() == "gnss_position") {
      first = &m;
      break;
    }
  if (!first) {
    state.SkipWithError("no GNSS position fix");
    return;
  }
  // Propagate to the fix's time of validity, splitting the IMU row there (as RunFilter does).
  TimeNs t_prev = f.state().nav.t;
  for (const ImuSample& row : d.imu) {
    if (row.t <= t_prev) continue;
    const ImuIncrement inc = ImuIncrement::FromSample(row, t_prev);
    if (row.t >= first->m.t) {
      if (first->m.t > t_prev) f.Propagate(inc.Part(first->m.t - t_prev), NsToSeconds(inc.dt));
      break;
    }
    f.Propagate(inc);
    t_prev = row.t;
  }
  if (f.state().nav.t != first->m.t) {
    state.SkipWithError("could not propagate to the first fix");
    return;
  }
  for (auto _ : state) {
    Innovation in = f.Update(*first->model, first->m);
    benchmark::DoNotOptimize(in.nis);
  }
}
BENCHMARK(BM_EskfGnssPositionUpdate);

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
