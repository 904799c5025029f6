// Speed of the simulator (issue 12's target: at least 1000 x real time in sea state 4 on one
// core, i.e. the 30 min `coastal` in under 1.8 s). Per scenario: the truth and perfect IMU
// (VoyageCache, the part that waves make expensive), a whole simulation (matched and realistic
// sensors, truth included), and writing the data set. Counters: CPU per IMU sample and the
// real-time factor (voyage seconds per CPU second). And one call of the wave motion.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "seanav/core/dataset.h"
#include "seanav/sim/simulate.h"
#include "seanav/sim/waves.h"

namespace {

using namespace seanav;
using namespace seanav::sim;

Scenario Load(const char* name) {
  return LoadScenario(std::string(SEANAV_SOURCE_DATA_DIR) + "/scenarios/" + name + ".yaml");
}

double Seconds(const Scenario& sc) { return sc.MakeVoyage().duration(); }

void Report(benchmark::State& state, const Scenario& sc) {
  const double seconds = Seconds(sc);
  const double samples = seconds * sc.imu_rate_hz;
  state.counters["per_imu_sample"] = benchmark::Counter(
      samples, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["x_real_time"] =
      benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Truth(benchmark::State& state, const char* name) {
  const Scenario sc = Load(name);
  for (auto _ : state) {
    VoyageCache cache(sc);
    benchmark::DoNotOptimize(cache.perfect_imu().data());
  }
  Report(state, sc);
}

void BM_Simulate(benchmark::State& state, const char* name, const char* model) {
  const Scenario sc = Load(name);
  SimulationOptions so;
  so.model = model;
  for (auto _ : state) {
    Dataset d = Simulate(sc, so);
    benchmark::DoNotOptimize(d.imu.data());
  }
  Report(state, sc);
}

void BM_Write(benchmark::State& state, const char* name) {
  const Scenario sc = Load(name);
  const Dataset d = Simulate(sc, SimulationOptions{});
  const std::string dir =
      (std::filesystem::temp_directory_path() / "seanav_bench_simulator").string();
  for (auto _ : state) WriteDataset(d, dir);
  Report(state, sc);
  std::filesystem::remove_all(dir);
}

// One evaluation of the wave motion (60 components, sea state 4): on a steady track (the
// coefficients kept from the call before), on a turning one (recomputed on every call), and
// with the phases rotated from an anchor as the IMU's quadrature does.
WaveTrack Turning(double t) {
  WaveTrack w;
  w.s_along = 5.0 * t;
  w.s_along_rate = 5.0 + 0.01 * t;
  w.heading = 0.02 * t;
  w.heading_rate = 0.02;
  return w;
}

void BM_WaveAt(benchmark::State& state, bool turning, bool anchored) {
  const WaveMotion waves(SeaStatePreset(4), 1);
  WaveCoefficients cache;
  WavePhases anchor;
  double t = 0.0, sink = 0.0;
  for (auto _ : state) {
    t += 0.01;
    WaveTrack tr = Turning(turning ? t : 0.0);
    tr.s_along = 5.0 * t;
    if (anchored) waves.Phases(t - 0.002, tr.s_along - 0.01, &anchor);
    sink += waves.At(t, tr, &cache, anchored ? &anchor : nullptr).roll.accel;
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK_CAPTURE(BM_WaveAt, steady, false, false);
BENCHMARK_CAPTURE(BM_WaveAt, turning, true, false);
BENCHMARK_CAPTURE(BM_WaveAt, steady_anchor_each_call, false, true);

#define SEANAV_SCENARIO(name)                                                            \
  BENCHMARK_CAPTURE(BM_Truth, name, #name)->Unit(benchmark::kMillisecond)->MinTime(2.0); \
  BENCHMARK_CAPTURE(BM_Simulate, name##_matched, #name, "matched")                       \
      ->Unit(benchmark::kMillisecond)                                                    \
      ->MinTime(2.0);                                                                    \
  BENCHMARK_CAPTURE(BM_Simulate, name##_realistic, #name, "realistic")                   \
      ->Unit(benchmark::kMillisecond)                                                    \
      ->MinTime(2.0);                                                                    \
  BENCHMARK_CAPTURE(BM_Write, name, #name)->Unit(benchmark::kMillisecond)->Iterations(2);

SEANAV_SCENARIO(coastal)           // sea state 4, 30 min, 5 turns and 4 speed changes
SEANAV_SCENARIO(open_sea_outages)  // sea state 5, 2 h, long straight legs
SEANAV_SCENARIO(harbour)           // calm, 14 min

}  // namespace

BENCHMARK_MAIN();
