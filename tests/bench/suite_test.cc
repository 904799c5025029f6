// Suites (strict reading, expansion, shards), the statistics over seeds, paired comparisons,
// merging and the baseline check of seanav::bench.
#include "seanav/bench/suite.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "seanav/bench/baselines.h"
#include "seanav/bench/results.h"

namespace seanav::bench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::vector<std::string> kScenarios{std::string(SEANAV_SOURCE_DIR) + "/data/scenarios"};

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_suite_test_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

std::string LoadError(const std::string& text) {
  try {
    (void)LoadSuite(Write("bad", text), kScenarios);
  } catch (const SuiteError& e) {
    return e.what();
  }
  return "";
}

TEST(Suite, EveryShippedSuiteLoads) {
  for (const auto& f : fs::directory_iterator(std::string(SEANAV_SOURCE_DIR) + "/data/suites")) {
    const Suite s =
        LoadSuite(f.path().string(), kScenarios, {std::string(SEANAV_SOURCE_DIR) + "/data/logs"});
    EXPECT_EQ(s.name, f.path().stem().string()) << f.path();
    EXPECT_FALSE(ExpandRuns(s, kScenarios).empty() && s.logs.empty()) << f.path();
  }
}

TEST(Suite, BadInputIsRefusedWithFileLineAndWhatWasExpected) {
  const std::string head = "name: x\nscenarios: [coastal]\n";
  std::string e = LoadError(head + "estimators: [eskf]\nseed: 3\n");
  EXPECT_NE(e.find(":4: suite: unknown key 'seed'"), std::string::npos) << e;
  e = LoadError(head + "estimators: [ekf]\n");
  EXPECT_NE(e.find("unknown estimator 'ekf'"), std::string::npos) << e;
  e = LoadError("name: x\nscenarios: [nowhere]\nestimators: [eskf]\n");
  EXPECT_NE(e.find("scenario 'nowhere' not found"), std::string::npos) << e;
  e = LoadError(head + "estimators:\n  - a: {estimator: eskf, options: {second_order: maybe}}\n");
  EXPECT_NE(e.find("estimator 'a'"), std::string::npos) << e;
  e = LoadError(head + "estimators: [eskf, eskf]\n");
  EXPECT_NE(e.find("label 'eskf' twice"), std::string::npos) << e;
  e = LoadError(head + "estimators: [eskf]\nseeds: 2.5\n");
  EXPECT_NE(e.find(":4: suite.seeds: expected an integer >= 1"), std::string::npos) << e;
  e = LoadError(head + "estimators: [eskf]\noptions: {window: 5}\n");
  EXPECT_NE(e.find("no estimator of the suite has 'window'"), std::string::npos) << e;
  e = LoadError(head + "estimators: [eskf]\nmodels: [perfect]\n");
  EXPECT_NE(e.find("model"), std::string::npos) << e;
  e = LoadError(head + "estimators: [crlb]\n");
  EXPECT_NE(e.find("bound: true"), std::string::npos) << e;
  e = LoadError(head + "estimators: [eskf\n");
  EXPECT_NE(e.find("YAML syntax"), std::string::npos) << e;
}

// Through suite_fuzz on hand-made inputs: an option name or label that is a list escaped as
// yaml-cpp's TypedBadConversion (no file named), and a first_seed beyond uint64 was cast
// (undefined behaviour) before its check. Both are refused with the line now.
TEST(Suite, KeysThatAreNotNamesAndSeedsBeyondUint64AreRefused) {
  const std::string head = "name: x\nscenarios: [coastal]\nestimators: [eskf]\n";
  std::string e = LoadError(head + "options:\n  [a]: 1\n");
  EXPECT_NE(e.find(":5: options: expected an option name"), std::string::npos) << e;
  e = LoadError("name: x\nscenarios: [coastal]\nestimators:\n  - {[a]: {estimator: eskf}}\n");
  EXPECT_NE(e.find(":4: suite.estimators: expected a label"), std::string::npos) << e;
  e = LoadError(head + "first_seed: 1e30\n");
  EXPECT_NE(e.find(":4: suite.first_seed: expected an integer >= 0"), std::string::npos) << e;
  e = LoadError(head + "first_seed: 18446744073709549568\n");  // the largest double < 2^64
  EXPECT_EQ(e, "");
}

TEST(Suite, BlocksExpandInOrderAndShardsPartitionTheRuns) {
  const Suite s = LoadSuite(Write("blocks", R"(name: blocks
estimators: [eskf]
models: [matched, realistic]
blocks:
  - scenarios: [paper_turn, harbour]
    seeds: 3
    first_seed: 10
  - scenarios: [coastal]
    estimators: [rts, batch-huber: {estimator: batch, options: {loss: huber}}]
    seeds: 2
)"),
                            kScenarios);
  ASSERT_EQ(s.blocks.size(), 2u);
  EXPECT_EQ(s.blocks[1].estimators[1].label, "batch-huber");
  EXPECT_EQ(s.blocks[1].estimators[1].options, (OptionValues{{"loss", "huber"}}));
  const std::vector<bench::Run> runs = ExpandRuns(s, kScenarios);
  ASSERT_EQ(runs.size(), 2u * 2 * 3 + 2 * 2);
  EXPECT_EQ(runs.front().Key(), "paper_turn/industrial/matched/seed10");
  EXPECT_EQ(runs[3].Key(), "paper_turn/industrial/realistic/seed10");
  EXPECT_EQ(runs.back().Key(), "coastal/industrial/realistic/seed1");
  for (int n : {1, 3, 4, 7, 40}) {
    std::multiset<std::size_t> seen;
    for (int i = 1; i <= n; ++i)
      for (const bench::Run& r : ShardRuns(runs, i, n)) seen.insert(r.index);
    EXPECT_EQ(seen.size(), runs.size()) << n;
    for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(seen.count(k), 1u) << n;
  }
  EXPECT_THROW(ShardRuns(runs, 0, 4), std::invalid_argument);
  EXPECT_THROW(ShardRuns(runs, 5, 4), std::invalid_argument);
}

TEST(Suite, TwoBlocksMakingTheSameRunAreRefused) {
  const Suite s = LoadSuite(Write("dup", R"(name: dup
estimators: [eskf]
blocks:
  - {scenarios: [harbour], seeds: 3}
  - {scenarios: [harbour], seeds: 2, first_seed: 2}
)"),
                            kScenarios);
  EXPECT_THROW(ExpandRuns(s, kScenarios), SuiteError);
}

TEST(Stat, StudentIntervalAgainstTheTable) {
  // t_{0.975, 4} = 2.776445 (any table of Student's t).
  const Stat s = ComputeStat({1.0, 2.0, 3.0, 4.0, 5.0, NAN});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.se, std::sqrt(2.5 / 5.0), 1e-15);
  EXPECT_NEAR(s.hi - s.mean, 2.776445 * s.se, 1e-6);
  EXPECT_TRUE(std::isnan(ComputeStat({7.0}).se));
}

TEST(Stat, TheIntervalCoversTheMeanNinetyFivePercentOfTheTime) {
  // 4000 samples of 6 normal values: the interval's coverage is 0.95 +- 0.0034 (1 sigma).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(2.0, 3.0);
  int covered = 0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> v(6);
    for (double& x : v) x = n(rng);
    const Stat s = ComputeStat(v);
    covered += s.lo <= 2.0 && 2.0 <= s.hi;
  }
  EXPECT_NEAR(covered / static_cast<double>(trials), 0.95, 0.012);
}

// A results object with one group, one label, the given per-seed values of one metric.
json Results(const std::vector<double>& values, int shard = 0, int count = 0) {
  json r;
  r["format"] = "seanav-bench results 1";
  r["suite"] = {{"name", "t"}, {"description", ""}, {"file", "t.yaml"}, {"text", "text"}};
  r["versions"] = {{"seanav", "v"}, {"simulator", "s"}};
  r["runs_total"] = values.size();
  r["shard"] = count ? json{{"index", shard}, {"count", count}} : json(nullptr);
  r["runs"] = json::array();
  for (std::size_t i = 0; i < values.size(); ++i)
    r["runs"].push_back(
        {{"key", "harbour/industrial/matched/seed" + std::to_string(i)},
         {"index", i},
         {"scenario", "harbour"},
         {"grade", "industrial"},
         {"model", "matched"},
         {"seed", i},
         {"bound", nullptr},
         {"timing", {{"wall_s", 1.0 + i}}},
         {"estimators",
          {{{"label", "eskf"},
            {"estimator", "eskf"},
            {"metrics", {{"h_rms_m", values[i]}}},
            {"outages", json::array()},
            {"nis", json::array()},
            {"log", json::array()},
            {"timing", {{"wall_s", 0.5}, {"cpu_s", 0.4}, {"realtime_factor", 100.0}}}}}}});
  return r;
}

TEST(Compare, PairedDifferencesFindAShiftThatTheSpreadOverSeedsHides) {
  // Seeds spread 1..10 m, B is A + 0.05 m +- 0.01: unpaired, the shift is lost in the spread;
  // paired, its interval excludes 0.
  std::vector<double> a, b;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 10; ++i) {
    a.push_back(1.0 + i);
    b.push_back(1.0 + i + 0.05 + noise(rng));
  }
  const std::string out = Compare(Results(a), Results(b), false);
  EXPECT_NE(out.find("h_rms_m"), std::string::npos) << out;
  EXPECT_NE(out.find("*"), std::string::npos) << out;
  EXPECT_NE(out.find("1 with an interval that excludes 0"), std::string::npos) << out;
  // An ablation against its base inside one results: label pairs.
  json both = Results(a);
  for (std::size_t i = 0; i < both["runs"].size(); ++i) {
    json e = both["runs"][i]["estimators"][0];
    e["label"] = "eskf-variant";
    e["metrics"]["h_rms_m"] = b[i];
    both["runs"][i]["estimators"].push_back(e);
  }
  const std::string paired = Compare(both, both, false, {{"eskf", "eskf-variant"}});
  EXPECT_NE(paired.find("A eskf vs B eskf-variant"), std::string::npos) << paired;
  EXPECT_NE(paired.find("1 with an interval that excludes 0"), std::string::npos) << paired;
  // No change: nothing significant.
  const std::string same = Compare(Results(a), Results(a), true);
  EXPECT_NE(same.find("0 with an interval that excludes 0"), std::string::npos) << same;
}

TEST(Merge, ShardsJoinIntoOneRunAndBadSetsAreRefused) {
  json whole = Results({1.0, 2.0, 3.0, 4.0});
  Aggregate(&whole);
  json s1 = Results({1.0, 2.0, 3.0, 4.0}, 1, 2), s2 = s1;
  s2["shard"]["index"] = 2;
  json r1 = json::array(), r2 = json::array();
  for (const json& r : s1["runs"]) (r["index"].get<int>() % 2 == 0 ? r1 : r2).push_back(r);
  s1["runs"] = r1;
  s2["runs"] = r2;
  const json m = Merge({s2, s1});
  EXPECT_EQ(WithoutTiming(m), WithoutTiming(whole));
  EXPECT_THROW(Merge({s1}), std::invalid_argument);  // shard 2 missing
  EXPECT_THROW(Merge({s1, s1}), std::invalid_argument);
  json other = s2;
  other["suite"]["text"] = "another suite";
  EXPECT_THROW(Merge({s1, other}), std::invalid_argument);
}

TEST(Baselines, EveryMovedOrMissingMetricIsNamedWithItsValueAndBaseline) {
  Baselines b;
  b.relative_tolerance = 0.05;
  b.cases["k/eskf"] = {{"h_rms_m", 1.0}, {"nees_pos", 3.0}};
  b.cases["k/rts"] = {{"h_rms_m", 0.5}};
  BaselineCases m;
  m["k/eskf"] = {{"h_rms_m", 1.04}, {"nees_pos", 3.2}};
  const std::vector<std::string> bad = CheckBaselines(b, m);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0], "k/eskf.nees_pos: 3.2, baseline 3 (tolerance 0.15)");
  EXPECT_NE(bad[1].find("k/rts: in the baseline but not measured"), std::string::npos);
  // Written and read back exactly.
  const std::string p = (fs::temp_directory_path() /
                         ("seanav_baselines_test_" + std::to_string(::getpid()) + ".yaml"))
                            .string();
  Suite s;
  s.name = "t";
  WriteBaselines(p, s, b);
  const Baselines r = ReadBaselines(p);
  EXPECT_EQ(r.cases, b.cases);
  EXPECT_EQ(r.relative_tolerance, 0.05);
}

// baselines_fuzz found a metric that is not a number escaping ReadBaselines as yaml-cpp's
// TypedBadConversion, which names no file; so did a key that is a list. Both name file and line.
TEST(Baselines, ANonNumberOrAKeyThatIsNoNameIsRefusedWithTheLine) {
  auto error = [](const std::string& text) -> std::string {
    const std::string p = Write("baselines_bad", text);
    try {
      (void)ReadBaselines(p);
    } catch (const YAML::Exception& e) {
      return std::string("yaml-cpp's exception: ") + e.what();
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).substr(p.size());
    }
    return "no error";
  };
  EXPECT_EQ(error("relative_tolerance: 0.05\ncases:\n  k/eskf:\n    h_rms_m: 1x\n"),
            ":4: expected a number");
  EXPECT_EQ(error("relative_tolerance: [1]\ncases: {}\n"), ":1: expected a number");
  EXPECT_EQ(error("relative_tolerance: 0.05\ncases:\n  k/eskf:\n    [a]: 1\n"),
            ":4: expected a name, got a list or a mapping");
  EXPECT_EQ(error("relative_tolerance: 0.05\ncases:\n  k/eskf:\n    h_rms_m: 1.5\n"), "no error");
}

}  // namespace
}  // namespace seanav::bench
