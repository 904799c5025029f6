// Strapdown mechanization against closed-form motion and theory: stationary on the rotating
// Earth, vertical-channel instability, Schuler oscillation, constant velocity east and north,
// coning and sculling orders, exact constant-rate motion, and splitting a step.
// Lines starting "[figure]" are the drift figures quoted in the closing notes.
#include "seanav/core/mechanization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using earth::Geodetic;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = earth::kDegToRad;
constexpr TimeNs kDt100Hz = 10'000'000;

// Mean of a vector function over [t0, t1] by composite Simpson (16 panels): the "exact" IMU
// reading of a smooth motion, independent of the mechanization.
Vector3d MeanOver(const std::function<Vector3d(double)>& f, double t0, double t1) {
  const int n = 16;
  const double h = (t1 - t0) / n;
  Vector3d s = f(t0) + f(t1);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(t0 + i * h);
  return s * h / 3.0 / (t1 - t0);
}

MechanizationOptions FullEarth(VerticalChannel vc) {
  MechanizationOptions o;
  o.vertical = vc;
  return o;
}

MechanizationOptions FlatNoGravity() {
  MechanizationOptions o;
  o.earth.flat_earth = true;
  o.earth.flat_gravity = 0.0;
  return o;
}

NavState StateAt(const Geodetic& g, const Vector3d& v_n, const Quaterniond& q_nb) {
  NavState s;
  s.pos_llh_or_ned = Vector3d(g.lat, g.lon, g.h);
  s.v_n = v_n;
  s.q_nb = q_nb;
  return s;
}

// Runs `steps` intervals of 10 ms with readings from `reading(t0, t1)` (mean rate, mean force),
// calling `observe(state)` after each step.
void RunImu(Strapdown* ins, int steps,
            const std::function<std::pair<Vector3d, Vector3d>(double, double)>& reading,
            const std::function<void(const NavState&)>& observe = nullptr, TimeNs dt = kDt100Hz) {
  for (int k = 0; k < steps; ++k) {
    const double t0 = NsToSeconds(ins->state().t), t1 = NsToSeconds(ins->state().t + dt);
    const auto [w, f] = reading(t0, t1);
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = w * NsToSeconds(dt);
    inc.dv = f * NsToSeconds(dt);
    ins->Step(inc);
    if (observe) observe(ins->state());
  }
}

// Stationary IMU on the rotating Earth with exact readings: w_b = C_bn w_ie_n, f_b = -C_bn g_n.
struct Stationary {
  Geodetic where{45.0 * kDeg, 10.0 * kDeg, 20.0};
  Quaterniond q_nb = so3::QuatFromEuler(30.0 * kDeg, 2.0 * kDeg, -3.0 * kDeg);
  std::pair<Vector3d, Vector3d> operator()(double, double) const {
    const Matrix3d C_bn = q_nb.toRotationMatrix().transpose();
    return {C_bn * earth::EarthRateNed(where.lat),
            -C_bn * earth::NormalGravityNed(where.lat, where.h)};
  }
};

TEST(Mechanization, StationaryOneHourHorizontalDriftBelow1cm) {
  const Stationary truth;
  Strapdown ins(FullEarth(VerticalChannel::kHold),
                StateAt(truth.where, Vector3d::Zero(), truth.q_nb));
  RunImu(&ins, 360000, truth);
  const EarthModel& em = ins.earth();
  const Vector3d err = em.Difference(ins.state().pos_llh_or_ned, em.FromGeodetic(truth.where));
  const double horiz = err.head<2>().norm();
  std::printf(
      "[figure] stationary 45 deg, 1 h, 100 Hz, height held: horizontal drift %.3e m, "
      "velocity %.3e m/s, attitude %.3e rad\n",
      horiz, ins.state().v_n.norm(),
      so3::Log(truth.q_nb.toRotationMatrix().transpose() * ins.state().q_nb.toRotationMatrix())
          .norm());
  EXPECT_LT(horiz, 0.01);
}

TEST(Mechanization, FreeVerticalChannelGrowsWithTheoreticalEFoldingTime) {
  const Stationary truth;
  const double dh0 = 1.0;  // m, initial height error
  Geodetic start = truth.where;
  start.h += dh0;
  Strapdown ins(FullEarth(VerticalChannel::kFree), StateAt(start, Vector3d::Zero(), truth.q_nb));
  RunImu(&ins, 360000, truth);  // 1 h
  const double dh = ins.state().pos_llh_or_ned(2) - truth.where.h;
  // Linearized: dh'' = (2 g / R) dh, so dh(t) = dh0 cosh(t / tau).
  const double tau_measured = 3600.0 / std::acosh(dh / dh0);
  const auto r = earth::Radii(truth.where.lat);
  const double R = std::sqrt(r.meridian * r.prime_vertical);
  const double g = earth::NormalGravityNed(truth.where.lat, truth.where.h).norm();
  const double tau_theory = std::sqrt(R / (2.0 * g));
  std::printf(
      "[figure] free vertical channel, dh0 = 1 m: dh(1 h) = %.1f m, e-folding %.1f s vs "
      "sqrt(R/2g) = %.1f s (%.2f%%)\n",
      dh, tau_measured, tau_theory, 100.0 * (tau_measured / tau_theory - 1.0));
  EXPECT_GT(dh, 100.0);
  EXPECT_NEAR(tau_measured / tau_theory, 1.0, 0.02);
}

TEST(Mechanization, NorthVelocityErrorExcitesSchulerOscillation) {
  const Stationary truth;
  NavState s0 = StateAt(truth.where, Vector3d(0.1, 0.0, 0.0), truth.q_nb);
  Strapdown ins(FullEarth(VerticalChannel::kHold), s0);
  std::vector<double> crossings;
  double prev_v = 0.1, prev_t = 0.0;
  double max_north = 0.0;
  RunImu(&ins, 4 * 360000, truth, [&](const NavState& s) {
    const double t = NsToSeconds(s.t), v = s.v_n(0);
    if ((prev_v > 0) != (v > 0)) crossings.push_back(prev_t + (t - prev_t) * prev_v / (prev_v - v));
    prev_v = v;
    prev_t = t;
    max_north = std::max(max_north, std::abs(s.pos_llh_or_ned(0) - truth.where.lat) * 6.4e6);
  });
  ASSERT_GE(crossings.size(), 5u);
  // Half periods between successive zero crossings of the north velocity error.
  const double period_min =
      2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1) / 60.0;
  std::printf(
      "[figure] Schuler: 0.1 m/s north velocity error, 4 h: period %.2f min (theory 84.4), "
      "%zu zero crossings, max north error %.0f m\n",
      period_min, crossings.size(), max_north);
  EXPECT_NEAR(period_min, 84.4, 0.844);
  // Amplitude of the position oscillation: v0 / w_s = 0.1 / 1.24e-3 = 81 m.
  EXPECT_NEAR(max_north, 81.0, 10.0);
}

// Constant velocity along the ellipsoid at constant height, body axes aligned with the rotating
// n-frame (heading `yaw`). Readings from the kinematics:
//   w_b = C_bn (w_ie_n + w_en_n),  f_b = C_bn ((2 w_ie_n + w_en_n) x v_n - g_n)   (dv_n/dt = 0).
struct ConstantVelocity {
  std::function<Geodetic(double)> path;  // position at t
  Vector3d v_n;
  Quaterniond q_nb;
  std::pair<Vector3d, Vector3d> operator()(double t0, double t1) const {
    const Matrix3d C_bn = q_nb.toRotationMatrix().transpose();
    auto w = [&](double t) -> Vector3d {
      const Geodetic g = path(t);
      return C_bn * (earth::EarthRateNed(g.lat) + earth::TransportRateNed(g.lat, g.h, v_n));
    };
    auto f = [&](double t) -> Vector3d {
      const Geodetic g = path(t);
      const Vector3d wie = earth::EarthRateNed(g.lat),
                     wen = earth::TransportRateNed(g.lat, g.h, v_n);
      return C_bn * ((2.0 * wie + wen).cross(v_n) - earth::NormalGravityNed(g.lat, g.h));
    };
    return {MeanOver(w, t0, t1), MeanOver(f, t0, t1)};
  }
};

TEST(Mechanization, ConstantVelocityDueEastMatchesClosedForm) {
  const Geodetic p0{40.0 * kDeg, 5.0 * kDeg, 10.0};
  const double ve = 10.0;  // m/s
  const double R = earth::Radii(p0.lat).prime_vertical + p0.h;
  ConstantVelocity truth{[&](double t) {
                           return Geodetic{p0.lat, p0.lon + ve * t / (R * std::cos(p0.lat)), p0.h};
                         },
                         Vector3d(0, ve, 0), so3::QuatFromEuler(90.0 * kDeg, 0.0, 0.0)};
  Strapdown ins(FullEarth(VerticalChannel::kHold), StateAt(p0, truth.v_n, truth.q_nb));
  RunImu(&ins, 360000, truth);
  const EarthModel& em = ins.earth();
  const Vector3d err =
      em.Difference(ins.state().pos_llh_or_ned, em.FromGeodetic(truth.path(3600.0)));
  std::printf(
      "[figure] due east 10 m/s, 1 h: position error %.3e m (N %.2e, E %.2e), velocity %.2e m/s\n",
      err.norm(), err(0), err(1), (ins.state().v_n - truth.v_n).norm());
  EXPECT_LT(err.norm(), 0.01);  // stated tolerance: 1 cm after 36 km
}

TEST(Mechanization, ConstantVelocityDueNorthMatchesFinelyIntegratedReference) {
  const Geodetic p0{40.0 * kDeg, 5.0 * kDeg, 10.0};
  const double vn = 10.0;
  // Reference latitude: RK4 on dlat/dt = vn / (R_N(lat) + h) with 1 ms steps, tabulated.
  const double step = 1e-3;
  std::vector<double> lat_table{p0.lat};
  auto dlat = [&](double lat) { return vn / (earth::Radii(lat).meridian + p0.h); };
  for (int i = 0; i < 3601000; ++i) {
    const double l = lat_table.back();
    const double k1 = dlat(l), k2 = dlat(l + 0.5 * step * k1), k3 = dlat(l + 0.5 * step * k2),
                 k4 = dlat(l + step * k3);
    lat_table.push_back(l + step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4));
  }
  auto lat_at = [&](double t) {  // cubic Hermite between table points
    const double x = t / step;
    const int i = std::min(static_cast<int>(x), static_cast<int>(lat_table.size()) - 2);
    const double u = x - i, l0 = lat_table[i], l1 = lat_table[i + 1];
    const double d0 = dlat(l0) * step, d1 = dlat(l1) * step;
    return (2 * u * u * u - 3 * u * u + 1) * l0 + (u * u * u - 2 * u * u + u) * d0 +
           (-2 * u * u * u + 3 * u * u) * l1 + (u * u * u - u * u) * d1;
  };
  ConstantVelocity truth{[&](double t) {
                           return Geodetic{lat_at(t), p0.lon, p0.h};
                         },
                         Vector3d(vn, 0, 0), Quaterniond::Identity()};
  Strapdown ins(FullEarth(VerticalChannel::kHold), StateAt(p0, truth.v_n, truth.q_nb));
  RunImu(&ins, 360000, truth);
  const EarthModel& em = ins.earth();
  const Vector3d err =
      em.Difference(ins.state().pos_llh_or_ned, em.FromGeodetic(truth.path(3600.0)));
  std::printf(
      "[figure] due north 10 m/s, 1 h: position error %.3e m (N %.2e, E %.2e), velocity %.2e m/s\n",
      err.norm(), err(0), err(1), (ins.state().v_n - truth.v_n).norm());
  EXPECT_LT(err.norm(), 0.01);
}

// Classical coning: R(t) = Rz(W t) Rx(b) Rz(-W t), body rate w_b = W (-sin b sin Wt, sin b cos Wt,
// cos b - 1) (from R^T dR/dt = W [R^T e_z - e_z]x), increments in closed form.
double ConingAttitudeError(double rate_hz, bool coning) {
  const double W = 2.0 * M_PI * 2.0, b = 0.1, duration = 60.0;
  const TimeNs dt = static_cast<TimeNs>(std::llround(1e9 / rate_hz));
  MechanizationOptions o = FlatNoGravity();
  o.coning_correction = coning;
  // The return type is spelled out: `auto` would return an Eigen product expression that
  // refers to temporaries destroyed at the return (it read garbage in the Debug build).
  auto R_true = [&](double t) -> Eigen::Matrix3d {
    return so3::Exp(Vector3d(0, 0, W * t)) * so3::Exp(Vector3d(b, 0, 0)) *
           so3::Exp(Vector3d(0, 0, -W * t));
  };
  NavState s0;
  s0.q_nb = Quaterniond(R_true(0.0));
  Strapdown ins(o, s0);
  const int steps = static_cast<int>(std::llround(duration * rate_hz));
  for (int k = 0; k < steps; ++k) {
    const double t0 = NsToSeconds(ins.state().t), t1 = NsToSeconds(ins.state().t + dt);
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = Vector3d(std::sin(b) * (std::cos(W * t1) - std::cos(W * t0)),
                          std::sin(b) * (std::sin(W * t1) - std::sin(W * t0)),
                          W * (std::cos(b) - 1.0) * (t1 - t0));
    ins.Step(inc);
  }
  return so3::Log(R_true(duration).transpose() * ins.state().q_nb.toRotationMatrix()).norm();
}

TEST(Mechanization, ConingCorrectionRaisesTheOrderFromTwoToFour) {
  const double off100 = ConingAttitudeError(100, false), off200 = ConingAttitudeError(200, false);
  const double on100 = ConingAttitudeError(100, true), on200 = ConingAttitudeError(200, true);
  const double order_off = std::log2(off100 / off200), order_on = std::log2(on100 / on200);
  std::printf(
      "[figure] coning (2 Hz, half-angle 0.1 rad, 60 s): attitude error without correction "
      "%.2e rad (100 Hz) %.2e (200 Hz), order %.2f; with two-sample correction %.2e, %.2e, "
      "order %.2f\n",
      off100, off200, order_off, on100, on200, order_on);
  EXPECT_NEAR(order_off, 2.0, 0.2);
  EXPECT_NEAR(order_on, 4.0, 0.3);
  EXPECT_LT(on100, off100 / 100.0);
}

// Sculling: angular oscillation theta(t) = A sin(W t) about x and a linear oscillation
// f_b = (0, B sin Wt, 0) in phase with the angle. In the fixed frame f_z = B sin Wt sin(A sin Wt)
// rectifies: over whole periods its mean is B J1(A) (from sin(A sin x) = 2 sum J_{2k+1}(A)
// sin((2k+1) x)), while f_y averages to 0. (A force in phase with the RATE instead would be an
// exact differential, which the constant-rate base integrates exactly: no sculling error.)
double ScullingVelocityError(double rate_hz, bool sculling) {
  const double W = 2.0 * M_PI * 2.0, A = 0.1, B = 1.0, duration = 60.0;  // 120 whole periods
  const TimeNs dt = static_cast<TimeNs>(std::llround(1e9 / rate_hz));
  MechanizationOptions o = FlatNoGravity();
  o.sculling_correction = sculling;
  Strapdown ins(o, NavState{});
  const int steps = static_cast<int>(std::llround(duration * rate_hz));
  for (int k = 0; k < steps; ++k) {
    const double t0 = NsToSeconds(ins.state().t), t1 = NsToSeconds(ins.state().t + dt);
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = Vector3d(A * (std::sin(W * t1) - std::sin(W * t0)), 0, 0);
    inc.dv = Vector3d(0, B / W * (std::cos(W * t0) - std::cos(W * t1)), 0);
    ins.Step(inc);
  }
  const Vector3d v_true(0, 0, duration * B * std::cyl_bessel_j(1.0, A));
  return (ins.state().v_n - v_true).norm();
}

TEST(Mechanization, ScullingCorrectionRaisesTheOrder) {
  const double off100 = ScullingVelocityError(100, false),
               off200 = ScullingVelocityError(200, false);
  const double on100 = ScullingVelocityError(100, true), on200 = ScullingVelocityError(200, true);
  const double order_off = std::log2(off100 / off200), order_on = std::log2(on100 / on200);
  std::printf(
      "[figure] sculling (2 Hz, 0.1 rad, 1 m/s^2, 60 s, true v_z 2.99 m/s): velocity error without "
      "correction "
      "%.2e m/s (100 Hz) %.2e (200 Hz), order %.2f; with two-sample correction %.2e, %.2e, "
      "order %.2f\n",
      off100, off200, order_off, on100, on200, order_on);
  EXPECT_NEAR(order_off, 2.0, 0.2);
  EXPECT_GT(order_on, 3.7);
  EXPECT_LT(on100, off100 / 100.0);
}

// Constant body rate and specific force, flat Earth without gravity: the exact motion is
// R = R0 Exp(w t), v = R0 t Jl(w t) f, p = R0 t^2 Gamma2(w t) f; each step is exact and so is
// their composition, whatever the rate.
TEST(Mechanization, ConstantRateMotionIsReproducedToRounding) {
  const Vector3d w(0.3, -0.2, 0.5), f(1.0, 0.5, -0.3);
  NavState s0;
  s0.q_nb = so3::ExpQuat(Vector3d(0.1, 0.2, -0.3));
  Strapdown ins(FlatNoGravity(), s0);
  RunImu(&ins, 2000, [&](double, double) { return std::make_pair(w, f); });
  const double t = 20.0;
  const Matrix3d R0 = s0.q_nb.toRotationMatrix();
  const Vector3d wt = w * t;
  EXPECT_TRUE(test::MatricesNear(ins.state().q_nb.toRotationMatrix(), R0 * so3::Exp(wt), 1e-12));
  EXPECT_TRUE(test::MatricesNear(ins.state().v_n, R0 * t * so3::LeftJacobian(wt) * f, 1e-11));
  EXPECT_TRUE(
      test::MatricesNear(ins.state().pos_llh_or_ned, R0 * t * t * so3::Gamma2(wt) * f, 1e-9));
}

// Splitting an interval at an interior time and finishing it equals one step when the
// increments are constant: exactly (to rounding) in flat-Earth mode, where every part is exact.
NavState RunSplit(const MechanizationOptions& o, const NavState& s0, bool split) {
  Strapdown ins(o, s0);
  ImuIncrement inc;
  inc.dt = kDt100Hz;
  inc.dtheta = Vector3d(0.3, -0.2, 0.5) * 0.01;
  inc.dv = Vector3d(1.0, 0.5, -9.0) * 0.01;
  for (int k = 0; k < 10; ++k) ins.Step(inc);
  if (split) {
    const TimeNs first = 3'700'001;  // an arbitrary ns inside the interval
    ins.Step(inc.Part(first));
    ins.Step(inc.Part(inc.dt - first));
  } else {
    ins.Step(inc);
  }
  for (int k = 0; k < 10; ++k) ins.Step(inc);
  return ins.state();
}

TEST(Mechanization, SplittingAStepMatchesOneStep) {
  NavState s0;
  s0.v_n = Vector3d(3, -1, 0.2);
  s0.q_nb = so3::ExpQuat(Vector3d(0.1, 0.2, -0.3));
  MechanizationOptions flat;
  flat.earth.flat_earth = true;
  const NavState a = RunSplit(flat, s0, false), b = RunSplit(flat, s0, true);
  EXPECT_EQ(a.t, b.t);
  EXPECT_TRUE(test::MatricesNear(a.pos_llh_or_ned, b.pos_llh_or_ned, 1e-12));
  EXPECT_TRUE(test::MatricesNear(a.v_n, b.v_n, 1e-13));
  EXPECT_TRUE(test::MatricesNear(a.q_nb.toRotationMatrix(), b.q_nb.toRotationMatrix(), 1e-15));
  // Full Earth: gravity, Earth and transport rates are sampled at different mid points, so the
  // agreement is to the step's second-order slow-term error, not to rounding.
  NavState e0 = s0;
  e0.pos_llh_or_ned = Vector3d(0.7, 0.2, 50.0);
  const NavState c = RunSplit(MechanizationOptions{}, e0, false),
                 d = RunSplit(MechanizationOptions{}, e0, true);
  const EarthModel em{EarthModelOptions{}};
  EXPECT_LT(em.Difference(c.pos_llh_or_ned, d.pos_llh_or_ned).norm(), 1e-9);
  EXPECT_LT((c.v_n - d.v_n).norm(), 1e-9);
}

TEST(Mechanization, RejectsBadIntervalsAndOptions) {
  Strapdown ins(MechanizationOptions{}, NavState{});
  ImuIncrement inc;
  inc.dt = 0;
  EXPECT_THROW(ins.Step(inc), std::invalid_argument);
  inc.dt = 2 * kNsPerSecond;
  EXPECT_THROW(ins.Step(inc), std::invalid_argument);
  MechanizationOptions bad;
  bad.earth.origin.lat = 2.0;
  EXPECT_FALSE(bad.Validate().empty());
  EXPECT_THROW(Strapdown(bad, NavState{}), std::invalid_argument);
}

}  // namespace
}  // namespace seanav
