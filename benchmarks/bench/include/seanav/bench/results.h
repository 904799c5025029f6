// results.json (docs/benchmarks.md): statistics over seeds, the aggregate of a suite's runs,
// the printed table, report.md, merging shards and paired comparisons of two results.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace seanav::bench {

/// Mean over seeds with its standard error and the 95% interval of the mean, mean +- t se with
/// Student's t quantile for n - 1 degrees of freedom (n >= 2; se and the interval are NaN for
/// n = 1). Non-finite values are left out (n counts the rest).
struct Stat {
  std::size_t n = 0;
  double mean = 0.0, se = 0.0, lo = 0.0, hi = 0.0;
};
Stat ComputeStat(const std::vector<double>& values);

/// The aggregate of `results["runs"]`: per group (scenario/grade/model) and estimator label,
/// every metric's Stat over seeds, each outage's largest error, the mean timing, and the
/// chi-square interval of an N-run average NEES (3 dof, 95%) for the NEES-over-time figure.
/// Stored as results["aggregate"].
void Aggregate(nlohmann::json* results);

/// The comparison tables as printed (docs/benchmarks.md, "The table"), then each real log's
/// (results["logs"], seanav/bench/real_logs.h: per outage, then with every fix); timing last.
std::string FormatTables(const nlohmann::json& results);
/// report.md: the suite, the tables with standard errors and intervals, the figures (PNG files
/// under figures/, linked if they exist) and, last, the "## Time" section (the only part that
/// differs between a run and the merge of its shards).
std::string FormatReport(const nlohmann::json& results, const std::vector<std::string>& figures);

/// Joins the results of the shards of one suite (every shard 1..N once, the same suite text)
/// into the results of one run: runs and real logs in suite order, aggregate recomputed, timing
/// summed.
/// Throws std::invalid_argument naming what does not fit.
nlohmann::json Merge(const std::vector<nlohmann::json>& shards);

/// A copy without the "timing" members (at every depth): what must be equal between a run and
/// the merge of its shards.
nlohmann::json WithoutTiming(const nlohmann::json& j);

/// Paired comparison of B against A: for each group, estimator label and metric present in
/// both, the per-seed differences B - A over the seeds both ran, with mean, standard error and
/// 95% interval (Student's t), the relative change, and '*' where the interval excludes 0.
/// `significant_only` prints only those. With `pairs` {LA, LB}, only label LA of A against label
/// LB of B (A and B may be the same results: an ablation against its base, seed by seed).
std::string Compare(const nlohmann::json& a, const nlohmann::json& b, bool significant_only,
                    const std::vector<std::pair<std::string, std::string>>& pairs = {});

/// What else a paired comparison can do (seanav-bench compare --scenario, --ratio).
struct CompareOptions {
  bool significant_only = false;  ///< print only the starred metrics
  /// {LA, LB}: label LA of A against label LB of B (default: each label with itself).
  std::vector<std::pair<std::string, std::string>> pairs;
  /// {SA, SB}: scenario SA of A against scenario SB of B, grade and model alike (default: each
  /// scenario with itself). For two scenarios drawn from one seed_name (docs/voyages.md), e.g.
  /// a voyage with GNSS outliers against the same voyage without.
  std::vector<std::pair<std::string, std::string>> scenarios;
  /// Per-seed ratio B / A instead of the difference: mean, standard error, 95% interval (Student's
  /// t), '*' where the interval excludes 1. Seeds where A is 0 are left out.
  bool ratio = false;
};
std::string Compare(const nlohmann::json& a, const nlohmann::json& b, const CompareOptions& o);

/// Reads and checks a results.json. Throws std::runtime_error naming the file.
nlohmann::json ReadResults(const std::string& path);
/// Writes JSON to `path` through a temporary file and a rename (no partial file on failure).
void WriteJsonFile(const nlohmann::json& j, const std::string& path);

}  // namespace seanav::bench
