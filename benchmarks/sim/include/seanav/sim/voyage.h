// A vessel's voyage as a smooth, analytic horizontal track: speed and heading as functions of
// time, built from segments (change speed, cruise, turn). Docs: docs/voyages.md.
//
// Every profile is C1 in acceleration and yaw rate (both start and end each segment at zero
// rate of change), so the specific force and angular rate a perfect IMU would sense are
// continuous, and their means over any interval can be computed to rounding by quadrature.
//
//  - speed change dU over T:  a(s) = dU/T (1 - cos(2 pi s/T)),  s = t - t_start in [0, T]
//  - turn by angle A at peak rate r with ramp time R:  yaw rate r S(s), S rising from 0 to 1 as
//    (1 - cos(pi s/R))/2 over R, 1 in the middle, falling symmetrically; T = |A|/r + R. A turn at
//    a radius uses r = U / radius at the segment's (constant) speed. If |A|/r < R the ramp
//    shrinks to |A|/r (a pure raised cosine).
//  - cruise: constant speed and heading (a rhumb line on the ellipsoid).
#pragma once

#include <string>
#include <vector>

namespace seanav::sim {

struct Segment {
  enum class Type { kSpeed, kCruise, kTurn };
  Type type = Type::kCruise;
  double duration = 0.0;      ///< s; for turns derived from angle, rate and ramp
  double target_speed = 0.0;  ///< m/s (kSpeed)
  double turn_angle = 0.0;    ///< rad, signed: positive turns to starboard (yaw increases)
  double turn_rate = 0.0;     ///< rad/s, peak yaw rate, > 0 (kTurn; or derived from radius)
  double turn_radius = 0.0;   ///< m (kTurn, if given instead of the rate), 0 = not given
  double ramp = 5.0;          ///< s, yaw-rate ramp at each end of a turn (kTurn)
  int source_line = 0;        ///< line in the scenario file (for error messages), 0 = none
};

/// Speed, heading and their first two time derivatives at one time.
struct TrackPoint {
  double speed = 0.0;       ///< m/s over ground, along the heading
  double speed_dot = 0.0;   ///< m/s^2
  double speed_ddot = 0.0;  ///< m/s^3
  double heading = 0.0;     ///< rad, yaw from north towards east (not wrapped)
  double yaw_rate = 0.0;    ///< rad/s, heading rate relative to the local level frame n
  double yaw_accel = 0.0;   ///< rad/s^2
};

class Voyage {
 public:
  /// Throws std::invalid_argument (naming the segment and its line) if a segment is invalid:
  /// non-positive duration or speed, a turn with neither rate nor radius, a turn at a radius at
  /// zero speed.
  Voyage(double initial_speed, double initial_heading, std::vector<Segment> segments);

  /// Seconds from the start of the voyage to its end.
  double duration() const { return starts_.empty() ? 0.0 : starts_.back() + segs_.back().duration; }
  /// The track at s seconds after the start (clamped to [0, duration]: before the start the
  /// vessel keeps its initial state, after the end its final speed and heading).
  TrackPoint At(double s) const;
  /// Where a profile's derivative jumps (s from the start, ascending): the segment boundaries
  /// (the profiles are only C1 there) and the ends of each turn's ramps (the yaw acceleration
  /// has a kink). Quadrature should not straddle them.
  const std::vector<double>& boundaries() const { return boundaries_; }
  const std::vector<Segment>& segments() const { return segs_; }
  /// Largest |yaw rate| over the voyage (rad/s).
  double max_yaw_rate() const;

 private:
  std::vector<Segment> segs_;
  std::vector<double> starts_;    ///< start time of each segment (s)
  std::vector<double> speed0_;    ///< speed at each segment's start
  std::vector<double> heading0_;  ///< heading at each segment's start
  std::vector<double> boundaries_;
  double initial_speed_, initial_heading_;
};

const char* SegmentTypeName(Segment::Type t);

}  // namespace seanav::sim
