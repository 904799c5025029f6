// Benchmark suites (docs/benchmarks.md): which voyages, IMU grades, sensor models, estimators
// and Monte-Carlo seeds a benchmark runs, read strictly from a YAML file in data/suites/, and the
// runs it expands to. Every estimator of a run sees the same simulated data set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/core/estimate.h"
#include "seanav/eval/dropped.h"

namespace seanav::bench {

/// A bad suite file: the message names the file, the line and what was expected.
class SuiteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One estimator of a suite: a registered estimator (seanav-run --list) under a label, with its
/// own options on top of the suite's common ones. An ablation is a second entry of the same
/// estimator under another label (`batch-huber: {estimator: batch, options: {loss: huber}}`).
struct EstimatorEntry {
  std::string label;     ///< unique in the suite; `window` is also scored as `label/online`
  std::string name;      ///< the registered estimator
  OptionValues options;  ///< its own options (the suite's common ones come first)
};

/// A block of runs: the product scenarios x grades x models x seeds, each run with every
/// estimator of the block.
struct Block {
  std::vector<std::string> scenarios;  ///< scenario names (data/scenarios) or YAML paths
  std::vector<std::string> grades;     ///< IMU grades (sim::ImuGradeNames)
  std::vector<std::string> models;     ///< "matched", "realistic"
  std::vector<EstimatorEntry> estimators;
  std::uint64_t first_seed = 0;
  int seeds = 1;
  /// Also run `crlb` on the model-matched runs: each estimator's RMS over its bound.
  bool bound = true;
};

/// A real log of a suite (`logs:`, docs/benchmarks.md, "Real logs"): imported with its import
/// config (docs/logs.md), every estimator of the entry run on it twice, with every fix (the
/// consistency figures) and with the fixes of an outage schedule withheld (each outage scored
/// against the withheld fixes). A log that is not there is skipped, saying so.
struct LogEntry {
  std::string name;     ///< unique in the suite; the record's key is "log/<name>"
  std::string config;   ///< the import config's path
  std::string log_dir;  ///< the log's folder ("" = the config's log_dir)
  eval::OutageSchedule outages;
  /// The withheld fixes scored: these quality flags only (RTKLIB's Q; [1]: RTK-fixed); empty:
  /// all. The rest are withheld all the same.
  std::vector<int> score_quality{1};
  std::vector<EstimatorEntry> estimators;
  /// Every estimator's yaw (with all fixes) against this label's, at the epochs from
  /// yaw_from_s on: the share within yaw_within_deg. "" for none.
  std::string yaw_reference = "batch";
  double yaw_from_s = 60.0;
  double yaw_within_deg = 2.0;
};

struct Suite {
  std::string name;
  std::string description;
  std::string file;  ///< where it was read from
  std::string text;  ///< the file's content, recorded in results.json
  /// Options given to every estimator that has them (`options:` at the top level).
  OptionValues options;
  double truth_rate_hz = 10.0;  ///< the simulated truth's rate (Hz; must divide the IMU rate)
  std::vector<Block> blocks;    ///< simulated runs (none in a suite of real logs alone)
  std::vector<LogEntry> logs;
};

/// Reads a suite. Keys (top level; a `blocks:` list of mappings with the keys marked * overrides
/// them per block): name, description, scenarios*, grades*, models*, estimators*, seeds*,
/// first_seed*, bound*, options, truth_rate_hz, logs. `logs:` is a list of mappings with keys
/// config (a name in `log_dirs`, data/logs/NAME/import.yaml, or a path relative to the suite),
/// name, log_dir (relative to the suite), outages {start_s, length_s, spacing_s, end_margin_s},
/// score_quality, yaw_reference {label, from_s, within_deg} and estimators (default: the
/// top level's). A suite with `logs:` needs no scenarios. Every scenario must exist in
/// `scenario_dirs` (or be a path), every import config must read, every estimator and option
/// must be known, every label unique. Throws SuiteError naming the file and line.
Suite LoadSuite(const std::string& path, const std::vector<std::string>& scenario_dirs,
                const std::vector<std::string>& log_dirs = {});
/// `name_or_path` if it is a file, else dirs[i]/name_or_path.yaml for the first dir that has
/// it. Throws SuiteError listing the suites found.
std::string FindSuite(const std::string& name_or_path, const std::vector<std::string>& dirs);

/// One simulated data set and the estimators run on it.
struct Run {
  std::size_t index = 0;      ///< position in the suite's expansion (stable)
  std::size_t block = 0;      ///< the block it comes from
  std::string scenario;       ///< the scenario's name
  std::string scenario_file;  ///< its file
  std::string grade, model;
  std::uint64_t seed = 0;
  /// "scenario/grade/model/seedN": unique in a suite, the key of results and baselines.
  std::string Key() const;
  /// "scenario/grade/model": the runs of a group differ only by their seed.
  std::string Group() const;
};

/// Every run of the suite in a fixed order: blocks, then scenarios, grades, models, seeds.
/// Throws SuiteError if two blocks make the same run.
std::vector<Run> ExpandRuns(const Suite& suite, const std::vector<std::string>& scenario_dirs);

/// The runs of shard `index` of `count` (1-based): those whose index is index-1 modulo count,
/// so every shard gets a share of every scenario. Throws std::invalid_argument unless
/// 1 <= index <= count.
std::vector<Run> ShardRuns(const std::vector<Run>& runs, int index, int count);

/// The options an estimator entry runs with: the suite's common options the estimator has, then
/// its own.
OptionValues OptionsFor(const Suite& suite, const EstimatorEntry& e);

/// Whether the registered estimator `estimator` has an option `option`.
bool HasOption(const std::string& estimator, const std::string& option);

}  // namespace seanav::bench
