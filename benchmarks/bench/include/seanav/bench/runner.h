// Running one run of a suite (docs/benchmarks.md): simulate the data set (or take it from the
// cache), run every estimator of the run's block on it (and `crlb` on model-matched data), score
// each with seanav::eval, write the per-run CSV files and return the run's record for
// results.json. Each run is single-threaded: N runs in parallel use N cores.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "seanav/bench/suite.h"
#include "seanav/core/dataset.h"

namespace seanav::bench {

/// Where simulated data sets are kept: dir/<hash>/ (a data set folder, docs/dataset_format.md).
struct DatasetCache {
  std::string dir;  ///< "" = no cache
};

/// The simulator's version: a hash of the source files of core and the simulator, made at build
/// time, so any change to what could change a simulated data set changes it.
std::string SimulatorVersion();

/// The cache key of a run's data set: FNV-1a (64 bit) of the scenario file's content, the
/// grade, the model, the seed, the truth rate and SimulatorVersion(), as 16 hex digits.
std::string DatasetHash(const Run& run, double truth_rate_hz);

/// The run's data set: read from the cache if it is there, else simulated (and stored, written
/// to a temporary folder and renamed so a crash leaves no partial entry). *cached tells which.
Dataset RunDataset(const Run& run, double truth_rate_hz, const DatasetCache& cache,
                   bool* cached = nullptr);

/// Runs and scores every estimator of the run's block. With out_dir non-empty, writes
/// out_dir/runs/<run key>/<label>.csv per estimator (errors over time, docs/benchmarks.md),
/// bound.csv for crlb and, for the block's first seed, track.csv (positions of the truth, the
/// fixes and each estimator in the local level frame at the initial position). The record:
/// the run's identity, its data set, each estimator's metrics, outages, NIS and timing.
nlohmann::json RunOne(const Suite& suite, const Run& run, const DatasetCache& cache,
                      const std::string& out_dir);

/// The bound an estimator label is compared with: "S" for batch and rts (every measurement),
/// "L" for window's lagged estimates, "F" for filters and window/online.
std::string BoundFor(const std::string& estimator, bool online);

}  // namespace seanav::bench
