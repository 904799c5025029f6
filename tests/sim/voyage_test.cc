// Voyage profiles: closed-form end values, continuity, derivatives by finite differences.
#include "seanav/sim/voyage.h"

#include <gtest/gtest.h>

#include <cmath>

namespace seanav::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Segment Speed(double to, double T) {
  Segment s;
  s.type = Segment::Type::kSpeed;
  s.target_speed = to;
  s.duration = T;
  return s;
}
Segment Cruise(double T) {
  Segment s;
  s.type = Segment::Type::kCruise;
  s.duration = T;
  return s;
}
Segment TurnRate(double angle_deg, double rate_deg_s, double ramp = 5.0) {
  Segment s;
  s.type = Segment::Type::kTurn;
  s.turn_angle = angle_deg * kDeg;
  s.turn_rate = rate_deg_s * kDeg;
  s.ramp = ramp;
  return s;
}
Segment TurnRadius(double angle_deg, double radius) {
  Segment s;
  s.type = Segment::Type::kTurn;
  s.turn_angle = angle_deg * kDeg;
  s.turn_radius = radius;
  return s;
}

Voyage Mixed() {
  return Voyage(0.0, 10 * kDeg,
                {Cruise(10), Speed(4.0, 40), TurnRate(90, 3), Cruise(20), TurnRadius(-135, 50),
                 Speed(1.0, 25),
                 TurnRate(30, 5, 10)});  // the last: |A|/r = 6 s < ramp 10 s, so the ramp shrinks
}

TEST(Voyage, EndValuesAreExact) {
  const Voyage v = Mixed();
  // Turn durations: 90/3 + 5 = 35 s; radius 50 at 4 m/s: rate 0.08 rad/s, 135 deg / 0.08 + 5;
  // the last: ramp shrinks to 6 s, duration 12 s.
  const double t_turn2 = 135 * kDeg / 0.08 + 5.0;
  EXPECT_NEAR(v.duration(), 10 + 40 + 35 + 20 + t_turn2 + 25 + 12, 1e-12);
  const TrackPoint end = v.At(v.duration());
  EXPECT_NEAR(end.speed, 1.0, 1e-12);
  EXPECT_NEAR(end.heading, (10 + 90 - 135 + 30) * kDeg, 1e-12);
  // Just before the end (inside the last turn) the heading approaches the final value.
  EXPECT_NEAR(v.At(v.duration() - 1e-7).heading, end.heading, 1e-9);
  EXPECT_NEAR(v.At(50).speed, 4.0, 1e-12);
  EXPECT_NEAR(v.At(85).heading, 100 * kDeg, 1e-12);
  EXPECT_NEAR(v.max_yaw_rate(), 5 * kDeg, 1e-15);
}

TEST(Voyage, TurnAtRadiusHasThatRadiusOnItsPlateau) {
  const Voyage v = Mixed();
  const double t_mid = 10 + 40 + 35 + 20 + 0.5 * (135 * kDeg / 0.08 + 5.0);
  const TrackPoint p = v.At(t_mid);
  EXPECT_NEAR(p.speed / std::abs(p.yaw_rate), 50.0, 1e-9);
  EXPECT_LT(p.yaw_rate, 0.0);  // negative angle: to port
}

TEST(Voyage, ProfilesAreContinuousAndDerivativesMatchFiniteDifferences) {
  const Voyage v = Mixed();
  // Continuity of speed, heading, acceleration and yaw rate across every boundary.
  for (double b : v.boundaries()) {
    if (b <= 0.0 || b >= v.duration()) continue;
    const TrackPoint l = v.At(b - 1e-9), r = v.At(b + 1e-9);
    EXPECT_NEAR(l.speed, r.speed, 1e-8) << "at " << b;
    EXPECT_NEAR(l.heading, r.heading, 1e-8) << "at " << b;
    EXPECT_NEAR(l.speed_dot, r.speed_dot, 1e-7) << "at " << b;
    EXPECT_NEAR(l.yaw_rate, r.yaw_rate, 1e-7) << "at " << b;
  }
  // Derivatives against central differences, away from boundaries.
  const double h = 1e-4;
  for (double t = 0.37; t < v.duration(); t += 1.913) {
    const TrackPoint p = v.At(t), a = v.At(t + h), b = v.At(t - h);
    EXPECT_NEAR(p.speed_dot, (a.speed - b.speed) / (2 * h), 1e-7) << t;
    EXPECT_NEAR(p.speed_ddot, (a.speed_dot - b.speed_dot) / (2 * h), 1e-6) << t;
    EXPECT_NEAR(p.yaw_rate, (a.heading - b.heading) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(p.yaw_accel, (a.yaw_rate - b.yaw_rate) / (2 * h), 1e-6) << t;
  }
}

TEST(Voyage, InvalidSegmentsAreRejectedWithTheirIndex) {
  auto msg = [](std::vector<Segment> s, double u0 = 1.0) {
    try {
      Voyage v(u0, 0.0, std::move(s));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg({Cruise(10), Cruise(-1)}).find("segment 2 (cruise)"), std::string::npos);
  EXPECT_NE(msg({Speed(-1, 10)}).find("target speed"), std::string::npos);
  Segment both = TurnRate(10, 1);
  both.turn_radius = 10;
  EXPECT_NE(msg({both}).find("exactly one of rate and radius"), std::string::npos);
  EXPECT_NE(msg({TurnRadius(10, 30)}, 0.0).find("needs a speed > 0"), std::string::npos);
  EXPECT_NE(msg({TurnRate(0, 1)}).find("non-zero"), std::string::npos);
}

}  // namespace
}  // namespace seanav::sim
