// Accuracy baselines (docs/benchmarks.md, "Accuracy regression"): the key metrics of a suite's
// baseline runs (each block's first seed), stored in data/baselines/<suite>.yaml with a
// relative tolerance, written only on purpose (seanav-bench --update-baselines) and checked by
// tests/bench/baselines_test.cc. Absolute bounds, which no update rewrites, live in that test.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seanav/bench/suite.h"

namespace seanav::bench {

/// metric name -> value, per case "run key/label" (e.g. "coastal/industrial/matched/seed0/eskf";
/// the bound's case is ".../crlb").
using BaselineCases = std::map<std::string, std::map<std::string, double>>;

/// The metrics kept of each estimator: pos3d_rms_m, h_rms_m, h_p95_m, vel_rms_m_s, att_rms_deg,
/// yaw_rms_deg, nees_pos (where finite); of the bound, S/F/L horizontal and yaw sigma RMS.
BaselineCases BaselineMetrics(const nlohmann::json& run);

/// The baseline runs of a suite: each block's first seed.
std::vector<Run> BaselineRuns(const std::vector<Run>& runs, const Suite& suite);

struct Baselines {
  double relative_tolerance = 0.05;
  BaselineCases cases;
};
/// Throws std::runtime_error naming the file and what is wrong.
Baselines ReadBaselines(const std::string& path);
/// Writes the file (a comment says how it was made and how to remake it).
void WriteBaselines(const std::string& path, const Suite& suite, const Baselines& b);

/// Every difference beyond tolerance (|value - baseline| > tol |baseline| + 1e-9) and every
/// case or metric missing on either side, one line each: case, metric, value, baseline.
std::vector<std::string> CheckBaselines(const Baselines& baseline, const BaselineCases& measured);

}  // namespace seanav::bench
