#include "seanav/sim/truth.h"

#include <algorithm>
#include <cmath>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"

namespace seanav::sim {
Truth::Truth(Voyage voyage, const EarthModelOptions& earth, const Eigen::Vector3d& start_pos,
             TimeNs t0, std::shared_ptr<const WaveMotion> waves,
             const Eigen::Vector3d& imu_offset_b)
    : voyage_(std::move(voyage)),
      earth_(earth),
      start_pos_(start_pos),
      t0_(t0),
      waves_(std::move(waves)),
      imu_offset_b_(imu_offset_b) {
  if (waves_) {
    wave_dir_cos_ = std::cos(waves_->sea().direction);
    wave_dir_sin_ = std::sin(waves_->sea().direction);
  }
  State x0;
  x0 << start_pos_, 0.0;
  knots_.push_back(x0);
  cursor_index_ = 0;
  cursor_pos_ = x0;
}

Eigen::Vector3d Truth::VelocityN(double s) const {
  const TrackPoint p = voyage_.At(s);
  return {p.speed * std::cos(p.heading), p.speed * std::sin(p.heading), 0.0};
}

Truth::State Truth::PosDot(const State& x, double s) const {
  const Eigen::Vector3d v = VelocityN(s);
  State d;
  d(3) = v(0) * wave_dir_cos_ + v(1) * wave_dir_sin_;  // along the wave direction
  if (earth_.flat()) {
    d.head<3>() = v;
    return d;
  }
  const earth::RadiiT<double> r = earth::Radii(x(0));
  d.head<3>() = Eigen::Vector3d(v(0) / (r.meridian + x(2)),
                                v(1) / ((r.prime_vertical + x(2)) * std::cos(x(0))), -v(2));
  return d;
}

Truth::State Truth::Rk4(const State& p, double s, double h) const {
  const State k1 = PosDot(p, s);
  const State k2 = PosDot(p + 0.5 * h * k1, s + 0.5 * h);
  const State k3 = PosDot(p + 0.5 * h * k2, s + 0.5 * h);
  const State k4 = PosDot(p + h * k3, s + h);
  return p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

Truth::State Truth::Position(double s) const {
  if (s <= 0.0) {
    // Before the start the vessel moves with its initial velocity (at rest if it starts at rest).
    return s == 0.0 ? knots_[0] : Rk4(knots_[0], 0.0, s);
  }
  const long k = static_cast<long>(std::floor(s / kGridStep));
  // Extend the knots as far as needed, marching the grid.
  const long knot = k / kKnotSteps;
  while (static_cast<long>(knots_.size()) <= knot) {
    State p = knots_.back();
    const long base = (static_cast<long>(knots_.size()) - 1) * kKnotSteps;
    for (long j = 0; j < kKnotSteps; ++j)
      p = Rk4(p, static_cast<double>(base + j) * kGridStep, kGridStep);
    knots_.push_back(p);
  }
  if (cursor_index_ > k || cursor_index_ < knot * kKnotSteps) {
    cursor_index_ = knot * kKnotSteps;
    cursor_pos_ = knots_[static_cast<std::size_t>(knot)];
  }
  while (cursor_index_ < k) {
    cursor_pos_ = Rk4(cursor_pos_, static_cast<double>(cursor_index_) * kGridStep, kGridStep);
    ++cursor_index_;
  }
  const double rest = s - static_cast<double>(k) * kGridStep;
  return rest > 0.0 ? Rk4(cursor_pos_, static_cast<double>(k) * kGridStep, rest) : cursor_pos_;
}

TruthState Truth::AtSeconds(double s) const { return AtSeconds(s, Position(s), nullptr, true); }

Eigen::Vector3d Truth::Displace(const Eigen::Vector3d& pos, const Eigen::Vector3d& dp_n,
                                bool exact) const {
  if (exact || earth_.flat()) return earth_.Displace(pos, dp_n);
  // To first order in the offset (Groves Eq. 2.111): off by |dp|^2 / R, 5e-6 m for 5 m, which
  // moves gravity by 2e-11 m/s^2.
  const earth::RadiiT<double> r = earth::Radii(pos(0));
  return {pos(0) + dp_n(0) / (r.meridian + pos(2)),
          pos(1) + dp_n(1) / ((r.prime_vertical + pos(2)) * std::cos(pos(0))), pos(2) - dp_n(2)};
}

TruthState Truth::AtSeconds(double s, const State& track, const WavePhases* anchor,
                            bool exact_position) const {
  TruthState x;
  x.t = t0_ + SecondsToNs(s);
  const TrackPoint p = voyage_.At(s);
  const double c = std::cos(p.heading), sn = std::sin(p.heading);
  x.pos_llh_or_ned = track.head<3>();
  x.v_n = Eigen::Vector3d(p.speed * c, p.speed * sn, 0.0);
  x.a_n = Eigen::Vector3d(p.speed_dot * c - p.speed * p.yaw_rate * sn,
                          p.speed_dot * sn + p.speed * p.yaw_rate * c, 0.0);
  // Euler angles (roll, pitch, yaw) with their first and second derivatives.
  Eigen::Vector3d e(0.0, 0.0, p.heading), ed(0.0, 0.0, p.yaw_rate), edd(0.0, 0.0, p.yaw_accel);
  if (waves_) {
    const WaveState w = waves_->At(s, waves_->Track(p, track(3)), &wave_coefficients_, anchor);
    double op[3], ov[3], oa[3];
    waves_->OffsetN(w, p.heading, p.yaw_rate, p.yaw_accel, op, ov, oa);
    x.pos_llh_or_ned =
        Displace(x.pos_llh_or_ned, Eigen::Vector3d(op[0], op[1], op[2]), exact_position);
    x.v_n += Eigen::Vector3d(ov[0], ov[1], ov[2]);
    x.a_n += Eigen::Vector3d(oa[0], oa[1], oa[2]);
    e += Eigen::Vector3d(w.roll.value, w.pitch.value, w.yaw.value);
    ed += Eigen::Vector3d(w.roll.rate, w.pitch.rate, w.yaw.rate);
    edd += Eigen::Vector3d(w.roll.accel, w.pitch.accel, w.yaw.accel);
  }
  // C_nb = Rz(yaw) Ry(pitch) Rx(roll); body rate and its derivative from the Euler rates
  // (Titterton & Weston 2004, Eq. 3.52, differentiated).
  const double sf = std::sin(e(0)), cf = std::cos(e(0)), st = std::sin(e(1)), ct = std::cos(e(1));
  const Eigen::Matrix3d C_nb = (Eigen::AngleAxisd(e(2), Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(e(1), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(e(0), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const double fd = ed(0), td = ed(1), pd = ed(2);
  x.w_nb_b = Eigen::Vector3d(fd - pd * st, td * cf + pd * sf * ct, -td * sf + pd * cf * ct);
  const Eigen::Vector3d w_dot(
      edd(0) - edd(2) * st - pd * td * ct,
      edd(1) * cf - td * fd * sf + edd(2) * sf * ct + pd * (fd * cf * ct - td * sf * st),
      -edd(1) * sf - td * fd * cf + edd(2) * cf * ct + pd * (-fd * sf * ct - td * cf * st));
  x.q_nb = Eigen::Quaterniond(C_nb);
  if (x.q_nb.w() < 0.0) x.q_nb.coeffs() *= -1.0;
  if (!imu_offset_b_.isZero()) {
    // The IMU off the rotation centre: r_n = C_nb r_b, its velocity C_nb (w x r), acceleration
    // C_nb (w_dot x r + w x (w x r)) (the transport rate's part, |w_en| |r| ~ 1e-6 m/s, left out).
    const Eigen::Vector3d& r = imu_offset_b_;
    x.pos_llh_or_ned = Displace(x.pos_llh_or_ned, C_nb * r, exact_position);
    x.v_n += C_nb * x.w_nb_b.cross(r);
    x.a_n += C_nb * (w_dot.cross(r) + x.w_nb_b.cross(x.w_nb_b.cross(r)));
  }
  const Eigen::Vector3d w_ie = earth_.EarthRate(x.pos_llh_or_ned);
  const Eigen::Vector3d w_en = earth_.TransportRate(x.pos_llh_or_ned, x.v_n);
  Eigen::Vector3d g_n;
  if (earth_.flat()) {
    g_n = earth_.Gravity(x.pos_llh_or_ned);
  } else {
    g_n = earth::NormalGravityNed(x.pos_llh_or_ned(0),
                                  x.pos_llh_or_ned(2));  // exact closed form, not linearized
  }
  x.w_ib_b = C_nb.transpose() * (w_ie + w_en) + x.w_nb_b;
  x.f_b = C_nb.transpose() * (x.a_n + (2.0 * w_ie + w_en).cross(x.v_n) - g_n);
  return x;
}

ImuSample Truth::MeanImu(TimeNs t_begin, TimeNs t_end) const {
  // 2-point Gauss-Legendre nodes on [-1, 1] (Abramowitz & Stegun, Table 25.4), weights 1,
  // exact for cubics. Between the voyage's kinks the motion is smooth, and on an interval h the
  // rule's error in the mean is h^4 f^(4) / 4320: on coastal (sea state 4, up to 10 m/s) at
  // most 1e-11 rad/s and 3.3e-9 m/s^2 from a 5-point rule, at 2/5 of its cost
  // (tests/sim/simulate_test.cc, FastSimulatorMatchesReference). Ascending, so the position
  // cursor only moves forward.
  static constexpr double kX[2] = {-0.5773502691896258, 0.5773502691896258};
  const double a = NsToSeconds(t_begin - t0_), b = NsToSeconds(t_end - t0_);
  // Split where the profiles have kinks inside (a, b): the ascending boundaries after a, found
  // by bisection (this runs once per IMU row).
  const std::vector<double>& kinks = voyage_.boundaries();
  auto next_kink = std::upper_bound(kinks.begin(), kinks.end(), a);
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
  for (double lo = a; lo < b;) {
    const double hi = next_kink != kinks.end() && *next_kink < b ? *next_kink++ : b;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    lo = hi;
    // The positions in ascending order (the cursor moves forward), then the motion, with the
    // wave phases rotated from one anchor in the middle (any nearby time and displacement
    // serves: the rotation uses the nodes' own).
    const State pos[2] = {Position(mid + half * kX[0]), Position(mid + half * kX[1])};
    if (waves_) waves_->Phases(mid, 0.5 * (pos[0](3) + pos[1](3)), &wave_anchor_);
    for (int j = 0; j < 2; ++j) {
      // The IMU needs the position only for gravity and the Earth and transport rates: the
      // offsets from the track are added to first order.
      const TruthState x =
          AtSeconds(mid + half * kX[j], pos[j], waves_ ? &wave_anchor_ : nullptr, false);
      w += half * x.w_ib_b;
      f += half * x.f_b;
    }
  }
  ImuSample out;
  out.t = t_end;
  out.w_b = w / (b - a);
  out.f_b = f / (b - a);
  return out;
}

Eigen::Vector3d Truth::AntennaPosition(const TruthState& s, const Eigen::Vector3d& l_b) const {
  return earth_.Displace(s.pos_llh_or_ned, s.q_nb * l_b);
}

Eigen::Vector3d Truth::AntennaVelocity(const TruthState& s, const Eigen::Vector3d& l_b) const {
  const Eigen::Vector3d w_en = earth_.TransportRate(s.pos_llh_or_ned, s.v_n);
  const Eigen::Vector3d w_eb_b = s.w_nb_b + s.q_nb.conjugate() * w_en;
  const Eigen::Vector3d v_imu_n = s.v_n + s.q_nb * w_eb_b.cross(l_b);
  if (earth_.flat()) return v_imu_n;
  // Into the n-frame at the antenna (a receiver reports NED there): C_ne(antenna) C_en(IMU).
  // The two differ by |l| / R (3e-7 rad for 2 m), i.e. 2e-6 m/s at 6 m/s.
  const earth::Geodetic a = earth_.ToGeodetic(AntennaPosition(s, l_b));
  return earth::RotationEcefFromNed(a.lat, a.lon).transpose() *
         (earth::RotationEcefFromNed(s.pos_llh_or_ned(0), s.pos_llh_or_ned(1)) * v_imu_n);
}

}  // namespace seanav::sim
