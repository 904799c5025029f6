// Accuracy regression for the filters, the smoothers and the bound (fixed seeds). Two guards:
//  1. data/baselines/filters.yaml: the metrics measured when the baseline was last accepted,
//     each with a relative tolerance. Regenerate after an intended change with
//       SEANAV_UPDATE_BASELINES=1 build/release/bin/solvers_regression_test
//     and say why in the commit.
//  2. Absolute bounds written here, which a baseline update cannot move.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>

#include "seanav/core/csv.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

using namespace seanav::sim;

const std::string kBaselineFile = std::string(SEANAV_SOURCE_DIR) + "/data/baselines/filters.yaml";

struct Case {
  const char* scenario;
  const char* model;  ///< matched or realistic (sensors; docs/sensors.md)
  const char* estimator;
  // Absolute bounds (cannot be rewritten by a baseline update): horizontal RMS (m) and yaw RMS
  // (deg); roughly 2-3 times what was measured when they were set. For realistic sensors also
  // the mean position NEES (3 dof): under 2x its dof, as honest noise promises (0 = none).
  double max_h_rms;
  double max_yaw_rms_deg;
  double max_nees_pos = 0.0;
};

const Case kCases[] = {
    {"paper_straight", "matched", "paper_ekf", 3.0, 5.0},
    {"paper_straight", "matched", "eskf", 3.0, 5.0},
    {"paper_straight", "matched", "rts", 1.5, 5.0},
    {"paper_turn", "matched", "paper_ekf", 3.0, 3.0},
    {"paper_turn", "matched", "eskf", 3.0, 3.0},
    {"paper_turn", "matched", "rts", 1.2, 3.0},
    {"harbour", "matched", "eskf", 1.0, 2.0},
    {"harbour", "matched", "rts", 0.6, 1.0},
    {"coastal", "matched", "eskf", 1.0, 3.0},
    {"coastal", "matched", "rts", 0.6, 1.0},
    // The smoothers (window: its lagged estimates), and the bound, whose "h_rms_m" and
    // "yaw_rms_deg" are the RMS of its smoothing sigmas (Measure).
    {"coastal", "matched", "window", 0.8, 2.0},
    {"coastal", "matched", "batch", 0.6, 1.0},
    {"coastal", "matched", "crlb", 0.5, 0.6},
    // Realistic sensors: honest noise and, on the trawler's outages, re-acquisition.
    {"coastal", "realistic", "eskf", 1.0, 3.0, 6.0},
    {"trawler", "realistic", "eskf", 1.5, 3.0, 6.0},
    {"trawler", "realistic", "rts", 1.0, 3.0, 0.0},
};

std::map<std::string, double> Measure(const Dataset& d, const std::string& estimator) {
  const Trajectory t = MakeEstimator(estimator)->Run(d);
  if (!t.bounds.empty()) {
    // A bound: the RMS over the epochs of its horizontal and yaw sigmas, S, F and L.
    double h[3] = {0, 0, 0}, yaw[3] = {0, 0, 0};
    for (const BoundEpoch& b : t.bounds) {
      const Vector15d* v[3] = {&b.smoothing, &b.filtering, &b.lag};
      for (int i = 0; i < 3; ++i) {
        h[i] += v[i]->segment<2>(kPos).squaredNorm();
        yaw[i] += (*v[i])(kAtt + 2) * (*v[i])(kAtt + 2);
      }
    }
    const double n = static_cast<double>(t.bounds.size()), deg = 180.0 / M_PI;
    return {{"h_rms_m", std::sqrt(h[0] / n)},
            {"yaw_rms_deg", std::sqrt(yaw[0] / n) * deg},
            {"filtering_h_rms_m", std::sqrt(h[1] / n)},
            {"filtering_yaw_rms_deg", std::sqrt(yaw[1] / n) * deg},
            {"lag_h_rms_m", std::sqrt(h[2] / n)},
            {"lag_yaw_rms_deg", std::sqrt(yaw[2] / n) * deg}};
  }
  const eval::Summary s = eval::Summarize(eval::ComputeErrors(t, d));
  return {{"h_rms_m", s.horizontal.rms},
          {"h_p95_m", s.horizontal.p95},
          {"d_rms_m", s.down.rms},
          {"vel_rms_m_s", s.vel3d.rms},
          {"yaw_rms_deg", s.yaw.rms * 180.0 / M_PI},
          {"nees_pos", s.mean_nees_pos}};
}

TEST(Regression, FiltersAgainstBaselinesAndAbsoluteBounds) {
  const bool update = std::getenv("SEANAV_UPDATE_BASELINES") != nullptr;
  YAML::Node base;
  if (!update) {
    ASSERT_TRUE(std::ifstream(kBaselineFile).good())
        << kBaselineFile << " missing; create it with SEANAV_UPDATE_BASELINES=1";
    base = YAML::LoadFile(kBaselineFile);
  }
  const double rel_tol = update ? 0.0 : base["relative_tolerance"].as<double>();
  YAML::Node out;
  out["relative_tolerance"] = FormatDouble(update ? 0.05 : rel_tol);
  std::map<std::string, Dataset> data;
  for (const Case& c : kCases) {
    // Matched cases keep their old keys: "scenario/estimator/seed0".
    const std::string set = std::string(c.scenario) +
                            (std::string(c.model) == "matched" ? "" : std::string("-") + c.model);
    if (!data.count(set)) {
      SimulationOptions so;
      so.seed = 0;
      so.model = c.model;
      so.truth_rate_hz = 1.0;
      data[set] = Simulate(
          LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + c.scenario + ".yaml"),
          so);
    }
    const std::map<std::string, double> m = Measure(data[set], c.estimator);
    const std::string key = set + "/" + c.estimator + "/seed0";
    if (m.count("nees_pos")) {
      std::printf(
          "[figure] %-28s h_rms %.3f m  h_p95 %.3f m  vel_rms %.4f m/s  yaw_rms %.3f deg  NEES "
          "pos %.2f\n",
          key.c_str(), m.at("h_rms_m"), m.at("h_p95_m"), m.at("vel_rms_m_s"), m.at("yaw_rms_deg"),
          m.at("nees_pos"));
    } else {
      std::printf(
          "[figure] %-28s bound sigmas (RMS): horizontal S %.3f F %.3f L %.3f m, yaw S "
          "%.3f F %.3f L %.3f deg\n",
          key.c_str(), m.at("h_rms_m"), m.at("filtering_h_rms_m"), m.at("lag_h_rms_m"),
          m.at("yaw_rms_deg"), m.at("filtering_yaw_rms_deg"), m.at("lag_yaw_rms_deg"));
      // The bound's order cannot move with a baseline either: S <= L <= F.
      EXPECT_LE(m.at("h_rms_m"), m.at("lag_h_rms_m")) << key;
      EXPECT_LE(m.at("lag_h_rms_m"), m.at("filtering_h_rms_m")) << key;
    }
    EXPECT_LT(m.at("h_rms_m"), c.max_h_rms) << key << ": absolute bound";
    EXPECT_LT(m.at("yaw_rms_deg"), c.max_yaw_rms_deg) << key << ": absolute bound";
    if (c.max_nees_pos > 0.0) {
      EXPECT_LT(m.at("nees_pos"), c.max_nees_pos) << key << ": absolute bound";
    }
    for (const auto& [name, value] : m) {
      out["cases"][key][name] = FormatDouble(value);
      if (update) continue;
      const YAML::Node b = base["cases"][key][name];
      ASSERT_TRUE(b.IsDefined()) << key << "." << name << " not in " << kBaselineFile;
      const double want = b.as<double>();
      EXPECT_NEAR(value, want, rel_tol * std::abs(want) + 1e-9)
          << key << "." << name << " moved from its baseline " << want << " to " << value
          << " (if intended: SEANAV_UPDATE_BASELINES=1, and say why in the commit)";
    }
  }
  if (update) {
    YAML::Emitter em;
    em << YAML::Comment(
              "Filter, smoother and bound accuracy baselines, fixed seed 0, written by "
              "tests/solvers/regression_test.cc "
              "with SEANAV_UPDATE_BASELINES=1. Absolute bounds live in the test.")
       << out;
    std::ofstream(kBaselineFile, std::ios::trunc) << em.c_str() << "\n";
    std::printf("wrote %s\n", kBaselineFile.c_str());
  }
}

}  // namespace
}  // namespace seanav
