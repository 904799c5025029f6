// Estimator options: the table's strict parsing (types, ranges, unknown keys named), every
// estimator's options making it again unchanged, and options reaching the estimator's behaviour.
#include "seanav/solvers/options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Options, TableParsesStrictlyAndNamesWhatIsWrong) {
  bool b = false;
  double x = 0.5;
  int c = 0;
  OptionTable t;
  t.Bool("flag", &b, "a flag");
  t.Number("rate", &x, "Hz", "a rate", 0.0, 1.0, true, false);
  t.Choice("mode", &c, {"fast", "slow"}, "a mode");
  t.Set("flag", "true");
  t.Set("rate", "1");
  t.Set("mode", "slow");
  EXPECT_TRUE(b);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(c, 1);
  EXPECT_THAT(ErrorOf([&] { t.Set("rat", "0.5"); }),
              HasSubstr("unknown option 'rat' (options: flag, rate, mode)"));
  EXPECT_THAT(ErrorOf([&] { t.Set("flag", "yes"); }),
              HasSubstr("option 'flag': expected true or false, got 'yes'"));
  EXPECT_THAT(ErrorOf([&] { t.Set("rate", "0"); }), HasSubstr("expected a number in (0, 1]"));
  EXPECT_THAT(ErrorOf([&] { t.Set("rate", "0.5x"); }), HasSubstr("a finite number (Hz)"));
  EXPECT_THAT(ErrorOf([&] { t.Set("rate", "nan"); }), HasSubstr("a finite number"));
  EXPECT_THAT(ErrorOf([&] { t.Set("mode", "medium"); }), HasSubstr("one of fast|slow"));
  EXPECT_EQ(x, 1.0);  // a refused value leaves the field alone
  const std::vector<OptionInfo> list = t.List();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[1].unit, "Hz");
  EXPECT_EQ(list[1].range, "(0, 1]");
  EXPECT_EQ(list[1].value, "1");
  EXPECT_EQ(list[2].type, "fast|slow");
  int n = 3;
  t.Integer("count", &n, "a count", 0, 100);
  t.Set("count", "42");
  EXPECT_EQ(n, 42);
  EXPECT_THAT(ErrorOf([&] { t.Set("count", "4.5"); }), HasSubstr("expected an integer, got '4.5'"));
  EXPECT_THAT(ErrorOf([&] { t.Set("count", "101"); }), HasSubstr("an integer in [0, 100]"));
  EXPECT_THAT(ErrorOf([&] { t.Set("count", "-"); }), HasSubstr("expected an integer"));
  EXPECT_EQ(n, 42);
  EXPECT_EQ(t.List().back().type, "integer");
  EXPECT_EQ(ParseOptionAssignment("a=b=c"), std::make_pair(std::string("a"), std::string("b=c")));
  EXPECT_THROW(ParseOptionAssignment("novalue"), std::invalid_argument);
  EXPECT_THROW(ParseOptionAssignment("=1"), std::invalid_argument);
}

TEST(Options, EveryEstimatorListsItsOptionsAndIsMadeAgainFromThem) {
  for (const EstimatorInfo& info : Estimators()) {
    const auto est = info.make({});
    const OptionValues used = est->options();
    ASSERT_EQ(used.size(), info.options().size()) << info.name;
    for (std::size_t i = 0; i < used.size(); ++i) {
      EXPECT_EQ(used[i].first, info.options()[i].name) << info.name;
      EXPECT_EQ(used[i].second, info.options()[i].value) << info.name;  // the defaults
    }
    EXPECT_EQ(info.make(used)->options(), used) << info.name;
    EXPECT_THAT(ErrorOf([&] {
                  (void)MakeEstimator(info.name, {{"no_such_option", "1"}});
                }),
                HasSubstr("estimator " + info.name + ": unknown option 'no_such_option'"));
  }
  // A value that passes the field's range but not the options' Validate is refused too.
  EXPECT_THAT(ErrorOf([] {
                (void)MakeEstimator("ins", {{"gate_probability", "1"}});
              }),
              HasSubstr("gate_probability"));
}

TEST(Options, OptionsReachTheEstimator) {
  sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
  sc.gnss.velocity = true;  // paper_turn's GPS gives position only
  sim::SimulationOptions so;
  const Dataset d = sim::Simulate(sc, so);
  const Trajectory base = MakeEstimator("eskf")->Run(d);
  const Trajectory pos_only = MakeEstimator("eskf", {{"use_velocity", "false"}})->Run(d);
  // The GNSS updates (stationary ones may come beside them: paper_turn starts at rest).
  const auto count = [](const Trajectory& t, const std::string& kind) {
    std::size_t n = 0;
    for (const Innovation& in : t.innovations) n += in.kind == kind;
    return n;
  };
  EXPECT_EQ(count(pos_only, "gnss_position"), count(base, "gnss_position"));
  EXPECT_EQ(count(base, "gnss_velocity"), count(base, "gnss_position"));
  EXPECT_EQ(count(pos_only, "gnss_velocity"), 0u);
  // The options used are in the trajectory, defaults included.
  bool found = false;
  for (const auto& kv : pos_only.options)
    if (kv.first == "use_velocity") found = kv.second == "false";
  EXPECT_TRUE(found);
  EXPECT_EQ(pos_only.options.size(), base.options.size());
  // Dense output through an option; the last value of a key wins.
  const Trajectory dense =
      MakeEstimator("rts",
                    {{"dense_output", "true"}, {"dense_output", "false"}, {"dense_output", "true"}})
          ->Run(d);
  EXPECT_EQ(dense.dense.size(), d.imu.size() + 1);
  // The paper's filter has no gate; with one set, it rejects exactly the updates above
  // chi-square(3) at 0.999 = 16.266.
  const Trajectory gated = MakeEstimator("paper_ekf", {{"gate_probability", "0.999"}})->Run(d);
  for (const Innovation& in : gated.innovations) EXPECT_EQ(in.rejected, in.nis > 16.26624);
}

// The option 'use' picks measurement kinds by name, for every estimator: what a kind left out
// gave is gone and the rest is as with the kind's own switch off; an unknown name is refused with
// the registered kinds listed.
TEST(Options, UseNamesTheKindsEveryEstimatorTakes) {
  sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
  sc.gnss.velocity = true;
  const Dataset d = sim::Simulate(sc, sim::SimulationOptions{});
  const auto count = [](const Trajectory& t, const std::string& kind) {
    std::size_t n = 0;
    for (const Innovation& in : t.innovations) n += in.kind == kind;
    return n;
  };
  for (const std::string name : {"eskf", "rts", "window"}) {
    const Trajectory all = MakeEstimator(name)->Run(d);
    const Trajectory pos = MakeEstimator(name, {{"use", "gnss_position"}})->Run(d);
    const Trajectory off = MakeEstimator(name, {{"use_velocity", "false"},
                                                {"zero_velocity", "false"},
                                                {"zero_angular_rate", "false"}})
                               ->Run(d);
    ASSERT_GT(count(all, "gnss_velocity"), 10u) << name;
    EXPECT_EQ(count(pos, "gnss_velocity"), 0u) << name;
    EXPECT_EQ(count(pos, "zero_velocity"), 0u) << name;
    EXPECT_EQ(count(pos, "zero_angular_rate"), 0u) << name;
    EXPECT_EQ(count(pos, "gnss_position"), count(all, "gnss_position")) << name;
    ASSERT_EQ(pos.epochs.size(), off.epochs.size()) << name;
    for (std::size_t k = 0; k < pos.epochs.size(); ++k)
      ASSERT_EQ(pos.epochs[k].v_n, off.epochs[k].v_n) << name << " epoch " << k;
  }
  // batch has no innovations: its estimate is the one with the kinds' own switches off.
  const Trajectory bp = MakeEstimator("batch", {{"use", "gnss_position+zero_velocity"}})->Run(d);
  const Trajectory bo =
      MakeEstimator("batch", {{"use_velocity", "false"}, {"zero_angular_rate", "false"}})->Run(d);
  ASSERT_EQ(bp.epochs.size(), bo.epochs.size());
  for (std::size_t k = 0; k < bp.epochs.size(); ++k)
    ASSERT_EQ(bp.epochs[k].v_n, bo.epochs[k].v_n) << "batch epoch " << k;
  // The options used say so; 'all' is the default.
  bool found = false;
  for (const auto& kv : bp.options)
    found = found || (kv.first == "use" && kv.second == "gnss_position,zero_velocity");
  EXPECT_TRUE(found);
  EXPECT_THAT(ErrorOf([&] {
                (void)MakeEstimator("eskf", {{"use", "heading"}})->Run(d);
              }),
              HasSubstr("'heading' is not a registered measurement kind (registered: "
                        "gnss_position, gnss_velocity"));
  EXPECT_THAT(ErrorOf([&] {
                (void)MakeEstimator("eskf", {{"use", ","}});
              }),
              HasSubstr("option 'use': expected kind names or 'all'"));
}

}  // namespace
}  // namespace seanav
