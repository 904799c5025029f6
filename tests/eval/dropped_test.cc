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

TEST(DropWindows, ScheduleOnTheFixesSpan) {
  // The drive log's schedule: first fix at -3.372 s, last at 545.0 s; 40 s in, 15 s every 45 s,
  // ending by 30 s before the last: starts 36.628 + 45 k while start + 15 <= 515.0, k = 0..10.
  OutageSchedule s;
  const std::vector<DropWindow> w = ScheduleDropWindows(s, -3.372, 545.0);
  ASSERT_EQ(w.size(), 11u);
  EXPECT_EQ(w.front().start, 36'628'000'000LL);
  EXPECT_EQ(w.back().start, 486'628'000'000LL);
  EXPECT_EQ(w.back().length, 15 * kNsPerSecond);
  // What seanav-run --drop-gnss takes gives the same windows back.
  const std::vector<DropWindow> back = ParseDropWindows(FormatDropWindows(w));
  ASSERT_EQ(back.size(), w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(back[i].start, w[i].start);
    EXPECT_EQ(back[i].length, w[i].length);
  }
  // An outage that would end after last - margin is not laid: 501.628 > 500 here.
  EXPECT_EQ(ScheduleDropWindows(s, -3.372, 530.0).size(), 10u);
  OutageSchedule bad = s;
  bad.spacing_s = 10.0;  // below the length: outages would overlap
  EXPECT_THROW(ScheduleDropWindows(bad, 0.0, 500.0), std::invalid_argument);
  bad = s;
  bad.length_s = 0.0;
  EXPECT_THROW(ScheduleDropWindows(bad, 0.0, 500.0), std::invalid_argument);
  EXPECT_THROW(ScheduleDropWindows(s, 0.0, 80.0), std::invalid_argument);  // none fits
}

// A straight line at constant velocity, its states 10 ms apart, and fixes 4 ms after each state:
// the estimate between two states is on the line (interpolated), and only the fixes of the
// scored qualities count.
TEST(DroppedFixes, InterpolatesBetweenStatesAndScoresTheChosenQualities) {
  Dataset d;
  d.info.gnss.lever_arm_b.setZero();
  d.info.gnss.latency = 0.0;
  const earth::Geodetic p0{0.7, -1.8, 100.0};
  const Eigen::Vector3d v_n(3.0, 4.0, 0.0);  // 5 m/s
  const earth::LocalNed ned(p0);
  Trajectory t;
  for (int k = 0; k <= 1000; ++k) {
    StateEstimate e;
    e.t = k * 10'000'000LL;
    e.pos = ned.FromNed(v_n * (k * 0.01));
    e.v_n = v_n;
    t.dense.push_back(e);
    ImuSample s;
    s.t = e.t;
    d.imu.push_back(s);
  }
  const std::vector<DropWindow> w = ParseDropWindows("2:3");
  std::vector<GnssFix> fixes;
  for (int k = 0; k < 100; ++k) {
    GnssFix f;
    f.t = 1'004'000'000LL + k * 40'000'000LL;  // 4 ms after a state
    f.pos = ned.FromNed(v_n * NsToSeconds(f.t));
    f.quality = (k % 4 == 0) ? 2 : 1;
    fixes.push_back(f);
  }
  const DroppedFixes dropped = DropGnss(fixes, w);
  ASSERT_EQ(dropped.dropped.size(), 75u);  // 2.0 .. 5.0 s
  DropScoreOptions only_fixed;
  only_fixed.qualities = {1};
  const DropScore s = ScoreDroppedFixes(t, d, dropped, w, only_fixed)[0];
  EXPECT_EQ(s.unscored + s.fixes, 75u);
  EXPECT_EQ(s.unscored, 18u);  // k % 4 == 0 among k = 25 .. 99
  EXPECT_EQ(s.missing, 0u);
  // On the line: the nearest state, 4 ms before, would be 5 m/s x 4 ms = 2 cm off.
  EXPECT_LT(s.max_horizontal, 1e-4);
  const DropScore all = ScoreDroppedFixes(t, d, dropped, w)[0];
  EXPECT_EQ(all.fixes, 75u);
}

// A trajectory that estimates the lever arm and the time offset is scored with its own
// corrections: fixes made at the corrected antenna and stamped dt late score zero with them,
// and |v dt + dl| without.
TEST(DroppedFixes, ScoresWithTheTrajectorysLeverArmAndTimeOffset) {
  Dataset d;
  d.info.gnss.lever_arm_b = Eigen::Vector3d(0.2, 0.0, -1.0);
  d.info.gnss.latency = 0.0;
  const earth::Geodetic p0{0.7, -1.8, 100.0};
  const Eigen::Vector3d v_n(3.0, 4.0, 0.0);  // 5 m/s; level, heading north (identity attitude)
  const earth::LocalNed ned(p0);
  const Eigen::Vector3d dl(0.3, -0.1, 0.05);  // m, b = n here
  const double dt = 0.02;                     // s
  Trajectory t;
  t.layout = StateLayout({"lever_arm", "time_offset"});
  for (int k = 0; k <= 1000; ++k) {
    StateEstimate e;
    e.t = k * 10'000'000LL;
    e.pos = ned.FromNed(v_n * (k * 0.01));
    e.v_n = v_n;
    t.dense.push_back(e);
    ImuSample s;
    s.t = e.t;
    d.imu.push_back(s);
  }
  EstimateEpoch ep;
  ep.t = 0;
  ep.calibration = Eigen::Vector4d(dl(0), dl(1), dl(2), dt);
  t.epochs.push_back(ep);
  const std::vector<DropWindow> w = ParseDropWindows("2:3");
  std::vector<GnssFix> fixes;
  for (int k = 0; k < 100; ++k) {
    GnssFix f;
    f.t = 1'000'000'000LL + k * 40'000'000LL;
    // Valid dt before its stamp, at the antenna of the corrected lever arm.
    f.pos = ned.FromNed(v_n * (NsToSeconds(f.t) - dt) + d.info.gnss.lever_arm_b + dl);
    fixes.push_back(f);
  }
  const DroppedFixes dropped = DropGnss(fixes, w);
  EXPECT_LT(ScoreDroppedFixes(t, d, dropped, w)[0].max_horizontal, 1e-4);
  Trajectory plain = t;
  plain.layout = StateLayout();
  plain.epochs.clear();
  const Eigen::Vector3d off = -v_n * dt + dl;
  EXPECT_NEAR(ScoreDroppedFixes(plain, d, dropped, w)[0].max_horizontal, off.head<2>().norm(),
              1e-4);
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
