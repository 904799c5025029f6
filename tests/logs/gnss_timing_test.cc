// EstimateVelocityLatency (logs/gnss_timing.h) on fixes of a closed-form drive: a car at 6-17
// m/s along a winding track, 4 Hz, positions exact. Instantaneous velocities must give a
// latency of 0, velocities that are the mean over the interval before their stamp (a receiver
// differencing its epochs) half the interval, velocities stamped 0.1 s late 0.1 s; a car at
// rest gives no estimate.
#include "seanav/logs/gnss_timing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seanav/core/earth.h"

namespace seanav::logs {
namespace {

constexpr double kLat0 = 0.7, kLon0 = -1.8, kH0 = 1600.0;

// The track in the tangent plane at the origin (m), in closed form, and its velocity, the
// derivative (m/s): 6-17 m/s, turning.
Eigen::Vector2d P(double t) {
  return Eigen::Vector2d(10.0 * t + 30.0 * std::sin(0.2 * t), 40.0 * std::cos(0.15 * t) + 2.0 * t);
}
Eigen::Vector2d V(double t) {
  return Eigen::Vector2d(10.0 + 6.0 * std::cos(0.2 * t), -6.0 * std::sin(0.15 * t) + 2.0);
}

GnssFix FixAt(double t, const Eigen::Vector2d& v) {
  const earth::Geodetic o{kLat0, kLon0, kH0};
  GnssFix f;
  f.t = SecondsToNs(t);
  f.pos = earth::LocalNed(o).FromNed(Eigen::Vector3d(P(t).x(), P(t).y(), 0.0));
  f.has_velocity = true;
  f.v_n = Eigen::Vector3d(v.x(), v.y(), 0.0);
  f.sigma_pos = Eigen::Vector3d::Constant(0.01);
  f.sigma_vel = Eigen::Vector3d::Constant(0.05);
  return f;
}

enum class Kind { kInstant, kIntervalMean, kLate };

std::vector<GnssFix> Drive(Kind kind, double dt = 0.25, double duration = 300.0) {
  std::vector<GnssFix> out;
  for (double t = 10.0; t <= 10.0 + duration; t += dt) {
    Eigen::Vector2d v = V(t);
    if (kind == Kind::kIntervalMean) v = (P(t) - P(t - dt)) / dt;
    if (kind == Kind::kLate) v = V(t - 0.1);
    out.push_back(FixAt(t, v));
  }
  return out;
}

TEST(VelocityLatency, InstantaneousVelocitiesHaveNone) {
  const VelocityLatencyEstimate e = EstimateVelocityLatency(Drive(Kind::kInstant));
  ASSERT_TRUE(e.found) << e.Describe();
  EXPECT_NEAR(e.latency_s, 0.0, 2e-3) << e.Describe();
  EXPECT_LT(e.rms_at_estimate_m, 2e-3);
}

TEST(VelocityLatency, IntervalMeansAreValidHalfAnIntervalEarlier) {
  for (const double dt : {0.25, 1.0}) {
    const VelocityLatencyEstimate e =
        EstimateVelocityLatency(Drive(Kind::kIntervalMean, dt, 600.0));
    ASSERT_TRUE(e.found) << e.Describe();
    EXPECT_NEAR(e.latency_s, dt / 2, 2e-3) << "interval " << dt << ": " << e.Describe();
    EXPECT_LT(e.rms_at_estimate_m, 0.1 * e.rms_at_zero_m) << e.Describe();
  }
}

TEST(VelocityLatency, AStampedDelayIsFound) {
  const VelocityLatencyEstimate e = EstimateVelocityLatency(Drive(Kind::kLate));
  ASSERT_TRUE(e.found) << e.Describe();
  EXPECT_NEAR(e.latency_s, 0.1, 2e-3) << e.Describe();
}

TEST(VelocityLatency, NoMotionNoEstimate) {
  std::vector<GnssFix> still;
  for (int k = 0; k < 400; ++k) {
    GnssFix f = FixAt(0.0, Eigen::Vector2d::Zero());
    f.t = SecondsToNs(0.25 * k);
    f.v_n = Eigen::Vector3d(0.01, -0.01, 0.0);
    still.push_back(f);
  }
  const VelocityLatencyEstimate e = EstimateVelocityLatency(still);
  EXPECT_FALSE(e.found);
  EXPECT_EQ(e.pairs, 0u);
  EXPECT_NE(e.Describe().find("not estimated"), std::string::npos);
  EXPECT_FALSE(EstimateVelocityLatency({}).found);
}

}  // namespace
}  // namespace seanav::logs
