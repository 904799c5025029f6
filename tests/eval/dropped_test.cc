// Scoring against withheld GNSS fixes: the window syntax, the split, and the score checked
// against the truth. Fixes replaced by the truth's antenna must give the estimate's true
// antenna error, which ComputeDenseErrors gives independently at the IMU (equal up to the
// lever arm times the attitude error).
#include "seanav/eval/dropped.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seanav/core/earth.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav::eval {
namespace {

TEST(DropWindows, ParseAndRefuse) {
  const std::vector<DropWindow> w = ParseDropWindows("120:15,300:30.5");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].start, 120 * kNsPerSecond);
  EXPECT_EQ(w[1].length, 30'500'000'000LL);
  EXPECT_TRUE(w[0].Contains(120 * kNsPerSecond));
  EXPECT_FALSE(w[0].Contains(135 * kNsPerSecond));
  for (const char* bad : {"120", "120:0", "120:x", "100:30,120:5", "300:5,100:5", ""})
    EXPECT_THROW(ParseDropWindows(bad), std::invalid_argument) << bad;
}

double Check(const char* scenario) {
  sim::SimulationOptions so;
  so.seed = 3;
  so.truth_rate_hz = 0.0;  // truth at every IMU row
  Dataset d = sim::Simulate(
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + scenario + ".yaml"),
      so);
  const std::vector<DropWindow> w = ParseDropWindows("60:20,120:10");
  DroppedFixes dropped = DropGnss(d.gnss, w);
  EXPECT_EQ(dropped.dropped.size() + dropped.kept.size(), d.gnss.size());
  EXPECT_EQ(dropped.dropped.size(), 30u);  // 1 Hz
  for (const GnssFix& f : dropped.kept) EXPECT_FALSE(w[0].Contains(f.t) || w[1].Contains(f.t));
  Dataset kept = d;
  kept.gnss = dropped.kept;
  const Trajectory t = MakeEstimator("eskf", {{"dense_output", "true"}})->Run(kept);
  // The withheld fixes, scored as they are: their own noise is in the error.
  const std::vector<DropScore> noisy = ScoreDroppedFixes(t, kept, dropped, w);
  // The same fixes moved to the truth's antenna at their time of validity.
  DroppedFixes perfect = dropped;
  const TimeNs latency = SecondsToNs(d.info.gnss.latency);
  for (GnssFix& f : perfect.dropped) f.pos = TruthAt(d.truth, f.t - latency, d.info.earth).antenna;
  const std::vector<DropScore> exact = ScoreDroppedFixes(t, kept, perfect, w);
  // Independently: the dense errors at the IMU at the same times.
  const ErrorSeries e = ComputeDenseErrors(t, d);
  double worst = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(exact[i].fixes, i == 0 ? 20u : 10u);
    EXPECT_EQ(exact[i].missing, 0u);
    double max_h = 0.0, max_att = 0.0;
    for (const EpochError& x : e.epochs)
      for (const GnssFix& f : perfect.dropped)
        if (x.t == f.t - latency && w[i].Contains(f.t)) {
          max_h = std::max(max_h, x.horizontal);
          max_att = std::max(max_att, x.phi_n.norm());
        }
    const double tol = d.info.gnss.lever_arm_b.norm() * max_att + 1e-6;
    EXPECT_NEAR(exact[i].max_horizontal, max_h, tol) << scenario << " window " << i;
    EXPECT_GT(noisy[i].max_horizontal, 0.0);
    worst = std::max(worst, std::abs(exact[i].max_horizontal - max_h));
  }
  // Dead reckoning drifts: the 20 s window's largest error exceeds that of the 10 s one here.
  EXPECT_GT(exact[0].max_horizontal, exact[1].max_horizontal) << scenario;
  return worst;
}

TEST(DroppedFixes, ScoreMatchesTheTruthWithoutALeverArm) {
  // paper_turn has its antenna at the IMU: the two agree to rounding.
  EXPECT_LT(Check("paper_turn"), 1e-6);
}

TEST(DroppedFixes, ScoreMatchesTheTruthWithALeverArm) {
  // harbour: the antenna 3 m above and 0.5 m ahead of the IMU.
  (void)Check("harbour");
}

}  // namespace
}  // namespace seanav::eval
