// The real logs of a suite (docs/benchmarks.md, "Real logs"): import the log with its config,
// run every estimator of the entry on it with every fix (NIS and whiteness per kind, refusals,
// re-acquisitions, yaw against a reference estimator) and with the fixes of an outage schedule
// withheld (the largest and RMS horizontal error in each outage against the withheld fixes of
// the scored qualities), and return the log's record for results.json. A real log has no
// truth: the withheld fixes are the only reference, their own error (about 1 cm for RTK-fixed
// ones) included.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "seanav/bench/suite.h"

namespace seanav::bench {

/// Runs the suite's log `index`. With out_dir non-empty, writes out_dir/runs/log/<name>/:
/// outages.csv (per estimator and outage: fixes scored, largest and RMS horizontal error) and
/// yaw.csv (each estimator's yaw minus the reference's at the epochs compared). The record:
/// "key" "log/<name>", "index", the import's report, the schedule's windows, and per estimator
/// "full" (consistency with every fix) and "outages" with their median and worst. A log whose
/// files are absent gives a record with "skipped" (what is missing) and no estimators; a bad
/// log (unreadable, no outage fits) throws.
nlohmann::json RunLog(const Suite& suite, std::size_t index, const std::string& out_dir);

/// The median and the largest of the finite values (NaN, NaN if none).
std::pair<double, double> MedianAndWorst(const std::vector<double>& values);

}  // namespace seanav::bench
