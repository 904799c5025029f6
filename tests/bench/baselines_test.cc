// Accuracy regression of every estimator of the default suite and of the regression suite, on
// each block's first seed (one test per run). Two guards:
//  1. data/baselines/<suite>.yaml: the metrics measured when the baseline was last accepted,
//     each within a relative tolerance. Rewrite after an intended change with
//       build/release/bin/seanav-bench --suite <suite> --update-baselines
//     and say why in the commit.
//  2. Absolute bounds written here (kBounds), which no baseline update can move. Every
//     estimator of a baseline run must have one.
#include "seanav/bench/baselines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "seanav/bench/runner.h"
#include "seanav/bench/suite.h"

namespace seanav::bench {
namespace {

using nlohmann::json;

const std::vector<std::string> kScenarioDirs{std::string(SEANAV_SOURCE_DIR) + "/data/scenarios"};

// Absolute bounds: horizontal RMS (m) and yaw RMS (deg), roughly 2-3 times what was measured
// when they were set; for realistic sensors also the mean position NEES (3 dof; 0 = none).
struct Bound {
  double max_h_rms;
  double max_yaw_rms_deg;
  double max_nees_pos = 0.0;
};
// Key: scenario/model/label.
const std::map<std::string, Bound> kBounds = {
    // The paper's manoeuvres (INS alone drifts: its bound only catches a broken mechanization).
    {"paper_straight/matched/ins", {1500.0, 5.0}},
    {"paper_straight/matched/gnss", {4.5, 1e9}},
    {"paper_straight/matched/paper_ekf", {3.0, 5.0}},
    {"paper_straight/matched/eskf", {3.0, 5.0}},
    {"paper_straight/matched/rts", {1.5, 5.0}},
    {"paper_straight/matched/window", {2.0, 5.0}},
    {"paper_straight/matched/window/online", {3.0, 5.0}},
    {"paper_straight/matched/batch", {1.5, 5.0}},
    {"paper_turn/matched/ins", {600.0, 6.0}},
    {"paper_turn/matched/gnss", {4.5, 1e9}},
    {"paper_turn/matched/paper_ekf", {3.0, 3.0}},
    {"paper_turn/matched/eskf", {3.0, 3.0}},
    {"paper_turn/matched/rts", {1.2, 3.0}},
    {"paper_turn/matched/window", {2.0, 3.0}},
    {"paper_turn/matched/window/online", {3.0, 3.0}},
    {"paper_turn/matched/batch", {1.2, 3.0}},
    // Coastal: the filters, the smoothers.
    {"coastal/matched/ins", {1e6, 30.0}},
    {"coastal/matched/gnss", {3.0, 1e9}},
    {"coastal/matched/paper_ekf", {4.0, 5.0}},
    {"coastal/matched/eskf", {1.0, 3.0}},
    {"coastal/matched/rts", {0.6, 1.0}},
    {"coastal/matched/window", {0.8, 2.0}},
    {"coastal/matched/window/online", {1.0, 3.0}},
    {"coastal/matched/batch", {0.6, 1.0}},
    // Open sea with outages of 61, 121 and 301 s.
    {"open_sea_outages/matched/ins", {1e7, 60.0}},
    {"open_sea_outages/matched/gnss", {3.0, 1e9}},
    {"open_sea_outages/matched/paper_ekf", {60.0, 10.0}},
    {"open_sea_outages/matched/eskf", {30.0, 3.0}},
    {"open_sea_outages/matched/rts", {10.0, 1.5}},
    {"open_sea_outages/matched/window", {30.0, 3.0}},
    {"open_sea_outages/matched/window/online", {30.0, 3.0}},
    {"open_sea_outages/matched/batch", {3.0, 1.5}},
    // The regression suite.
    {"harbour/matched/eskf", {1.0, 2.0}},
    {"harbour/matched/rts", {0.6, 1.0}},
    {"coastal/realistic/eskf", {1.0, 3.0, 6.0}},
    {"trawler/realistic/eskf", {1.5, 3.0, 6.0}},
    {"trawler/realistic/rts", {1.0, 3.0}},
    // 3% of the fixes off by 30-100 m. Unprotected (gate_probability 0, or no loss), seed 0 gave
    // a mean position NEES of 24 (eskf) and 26 (batch), which the NEES bound catches.
    {"coastal_outliers_30_100/realistic/eskf", {1.0, 3.0, 6.0}},
    {"coastal_outliers_30_100/realistic/batch-huber", {0.6, 1.0, 6.0}},
};
// The bound's own sigmas (RMS over epochs, smoothing S), per scenario on matched data.
const std::map<std::string, Bound> kCrlbBounds = {
    {"paper_straight", {1.5, 5.0}},
    {"paper_turn", {1.2, 3.0}},
    {"coastal", {0.5, 0.6}},
    {"open_sea_outages", {2.0, 1.0}},
};

struct Case {
  std::string suite;
  Run run;
};

std::vector<Case> Cases() {
  std::vector<Case> v;
  for (const char* name : {"default", "regression"}) {
    const Suite s =
        LoadSuite(std::string(SEANAV_SOURCE_DIR) + "/data/suites/" + name + ".yaml", kScenarioDirs);
    for (const Run& r : BaselineRuns(ExpandRuns(s, kScenarioDirs), s)) v.push_back({name, r});
  }
  return v;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.suite << ": " << c.run.Key(); }

class Baseline : public ::testing::TestWithParam<Case> {};

TEST_P(Baseline, MetricsWithinToleranceOfTheBaselineAndInsideTheAbsoluteBounds) {
  const Case& c = GetParam();
  const Suite s = LoadSuite(std::string(SEANAV_SOURCE_DIR) + "/data/suites/" + c.suite + ".yaml",
                            kScenarioDirs);
  const json run = RunOne(s, c.run, DatasetCache{}, "");
  for (const json& e : run["estimators"]) {
    const std::string label = e["label"];
    const std::string key = c.run.scenario + "/" + c.run.model + "/" + label;
    const auto b = kBounds.find(key);
    ASSERT_NE(b, kBounds.end()) << key << ": no absolute bound in kBounds; add one";
    const json& m = e["metrics"];
    std::printf("[figure] %-44s h_rms %.3f m  yaw_rms %.3f deg  NEES pos %.2f\n", key.c_str(),
                m["h_rms_m"].get<double>(),
                m["yaw_rms_deg"].is_number() ? m["yaw_rms_deg"].get<double>() : NAN,
                m["nees_pos"].is_number() ? m["nees_pos"].get<double>() : NAN);
    EXPECT_LT(m["h_rms_m"].get<double>(), b->second.max_h_rms) << key << ": absolute bound";
    if (m["yaw_rms_deg"].is_number()) {
      EXPECT_LT(m["yaw_rms_deg"].get<double>(), b->second.max_yaw_rms_deg)
          << key << ": absolute bound";
    }
    if (b->second.max_nees_pos > 0.0) {
      EXPECT_LT(m["nees_pos"].get<double>(), b->second.max_nees_pos) << key << ": absolute bound";
    }
  }
  if (run["bound"].is_object()) {
    const json& bd = run["bound"];
    const auto b = kCrlbBounds.find(c.run.scenario);
    ASSERT_NE(b, kCrlbBounds.end()) << c.run.scenario << ": no absolute bound for crlb";
    EXPECT_LT(bd["S_h_rms_m"].get<double>(), b->second.max_h_rms);
    EXPECT_LT(bd["S_yaw_rms_deg"].get<double>(), b->second.max_yaw_rms_deg);
    // The bound's order cannot move with a baseline either: S <= L <= F.
    EXPECT_LE(bd["S_h_rms_m"].get<double>(), bd["L_h_rms_m"].get<double>());
    EXPECT_LE(bd["L_h_rms_m"].get<double>(), bd["F_h_rms_m"].get<double>());
  }
  // Against the stored baseline: only this run's cases.
  const std::string file = std::string(SEANAV_SOURCE_DIR) + "/data/baselines/" + c.suite + ".yaml";
  Baselines base = ReadBaselines(file);
  const std::string prefix = c.run.Key() + "/";
  for (auto it = base.cases.begin(); it != base.cases.end();)
    it = it->first.rfind(prefix, 0) == 0 ? std::next(it) : base.cases.erase(it);
  for (const std::string& line : CheckBaselines(base, BaselineMetrics(run)))
    ADD_FAILURE() << file << ": " << line << " (if intended: seanav-bench --suite " << c.suite
                  << " --update-baselines, and say why in the commit)";
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.suite + "_" + info.param.run.scenario + "_" + info.param.run.model;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Suites, Baseline, ::testing::ValuesIn(Cases()), Name);

}  // namespace
}  // namespace seanav::bench
