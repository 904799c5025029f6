#include "seanav/sim/voyage.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace seanav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Where(const Segment& s, std::size_t i) {
  std::ostringstream o;
  o << "segment " << i + 1 << " (" << SegmentTypeName(s.type);
  if (s.source_line > 0) o << ", line " << s.source_line;
  o << ")";
  return o.str();
}

// Integral of the ramp shape S over [0, s] for a turn of duration T with ramp R, and S, S'.
void RampShape(double s, double T, double R, double* integral, double* shape, double* shape_dot) {
  if (s < R) {
    *integral = 0.5 * s - R / (2.0 * kPi) * std::sin(kPi * s / R);
    *shape = 0.5 * (1.0 - std::cos(kPi * s / R));
    *shape_dot = 0.5 * kPi / R * std::sin(kPi * s / R);
  } else if (s <= T - R) {
    *integral = 0.5 * R + (s - R);
    *shape = 1.0;
    *shape_dot = 0.0;
  } else {
    const double q = T - s;
    *integral = (T - R) - (0.5 * q - R / (2.0 * kPi) * std::sin(kPi * q / R));
    *shape = 0.5 * (1.0 - std::cos(kPi * q / R));
    *shape_dot = -0.5 * kPi / R * std::sin(kPi * q / R);
  }
}

}  // namespace

const char* SegmentTypeName(Segment::Type t) {
  switch (t) {
    case Segment::Type::kSpeed:
      return "speed";
    case Segment::Type::kCruise:
      return "cruise";
    case Segment::Type::kTurn:
      return "turn";
  }
  return "?";
}

Voyage::Voyage(double initial_speed, double initial_heading, std::vector<Segment> segments)
    : segs_(std::move(segments)), initial_speed_(initial_speed), initial_heading_(initial_heading) {
  if (!(initial_speed >= 0.0) || !std::isfinite(initial_speed))
    throw std::invalid_argument("initial speed must be finite and >= 0 m/s");
  if (!std::isfinite(initial_heading))
    throw std::invalid_argument("initial heading must be finite");
  double t = 0.0, u = initial_speed, psi = initial_heading;
  boundaries_.push_back(0.0);
  for (std::size_t i = 0; i < segs_.size(); ++i) {
    Segment& s = segs_[i];
    switch (s.type) {
      case Segment::Type::kSpeed:
        if (!(s.target_speed >= 0.0) || !std::isfinite(s.target_speed))
          throw std::invalid_argument(Where(s, i) + ": target speed must be finite and >= 0 m/s");
        if (!(s.duration > 0.0) || !std::isfinite(s.duration))
          throw std::invalid_argument(Where(s, i) + ": duration must be > 0 s");
        break;
      case Segment::Type::kCruise:
        if (!(s.duration > 0.0) || !std::isfinite(s.duration))
          throw std::invalid_argument(Where(s, i) + ": duration must be > 0 s");
        s.target_speed = u;
        break;
      case Segment::Type::kTurn: {
        if (!std::isfinite(s.turn_angle) || s.turn_angle == 0.0)
          throw std::invalid_argument(Where(s, i) + ": turn angle must be finite and non-zero");
        const bool has_rate = s.turn_rate > 0.0, has_radius = s.turn_radius > 0.0;
        if (has_rate == has_radius)
          throw std::invalid_argument(Where(s, i) + ": give exactly one of rate and radius (> 0)");
        if (has_radius) {
          if (u <= 0.0)
            throw std::invalid_argument(
                Where(s, i) + ": a turn at a radius needs a speed > 0 (change speed first)");
          s.turn_rate = u / s.turn_radius;
        }
        if (!std::isfinite(s.turn_rate))
          throw std::invalid_argument(Where(s, i) + ": turn rate must be finite");
        if (!(s.ramp > 0.0) || !std::isfinite(s.ramp))
          throw std::invalid_argument(Where(s, i) + ": ramp must be > 0 s");
        const double plateau = std::abs(s.turn_angle) / s.turn_rate;
        if (plateau < s.ramp) s.ramp = plateau;
        s.duration = plateau + s.ramp;
        s.target_speed = u;
        break;
      }
    }
    if (s.type == Segment::Type::kTurn) {
      // The yaw jerk jumps where the ramps meet the plateau: the yaw acceleration has a kink
      // there, and the lever-arm acceleration with it.
      boundaries_.push_back(t + s.ramp);
      if (s.duration - s.ramp > s.ramp) boundaries_.push_back(t + s.duration - s.ramp);
    }
    starts_.push_back(t);
    speed0_.push_back(u);
    heading0_.push_back(psi);
    t += s.duration;
    u = s.target_speed;
    if (s.type == Segment::Type::kTurn) psi += s.turn_angle;
    boundaries_.push_back(t);
  }
}

TrackPoint Voyage::At(double s) const {
  TrackPoint p;
  if (segs_.empty() || s <= 0.0) {
    p.speed = initial_speed_;
    p.heading = initial_heading_;
    return p;
  }
  if (s >= duration()) {
    const Segment& last = segs_.back();
    p.speed = last.target_speed;
    p.heading = heading0_.back() + (last.type == Segment::Type::kTurn ? last.turn_angle : 0.0);
    return p;
  }
  const std::size_t i = static_cast<std::size_t>(
                            std::upper_bound(starts_.begin(), starts_.end(), s) - starts_.begin()) -
                        1;
  const Segment& g = segs_[i];
  const double tau = s - starts_[i];
  const double T = g.duration;
  p.speed = speed0_[i];
  p.heading = heading0_[i];
  switch (g.type) {
    case Segment::Type::kSpeed: {
      const double du = g.target_speed - speed0_[i];
      const double w = 2.0 * kPi / T;
      p.speed += du * (tau / T - std::sin(w * tau) / (2.0 * kPi));
      p.speed_dot = du / T * (1.0 - std::cos(w * tau));
      p.speed_ddot = du / T * w * std::sin(w * tau);
      break;
    }
    case Segment::Type::kCruise:
      break;
    case Segment::Type::kTurn: {
      double integral, shape, shape_dot;
      RampShape(tau, T, g.ramp, &integral, &shape, &shape_dot);
      const double r = std::copysign(g.turn_rate, g.turn_angle);
      p.heading += r * integral;
      p.yaw_rate = r * shape;
      p.yaw_accel = r * shape_dot;
      break;
    }
  }
  return p;
}

double Voyage::max_yaw_rate() const {
  double m = 0.0;
  for (const auto& s : segs_)
    if (s.type == Segment::Type::kTurn) m = std::max(m, s.turn_rate);
  return m;
}

}  // namespace seanav::sim
