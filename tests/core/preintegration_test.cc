// IMU preintegration against independent references: closed-form constant-rate motion and an
// RK4 integration of the flat-Earth equations, the stationary rotating Earth, an analytic wave
// motion in ECEF (convergence order of the residual at the true states), re-integration with a
// perturbed bias (first-order Jacobians), a Monte Carlo of noisy increments (covariance), central
// differences (residual Jacobians), the prediction, and the ablation without Earth rotation (a
// vessel at rest against closed forms). "[figure]" lines are quoted in docs/preintegration.md.
#include "seanav/core/preintegration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using test::MatricesNear;

constexpr double kDeg = earth::kDegToRad;

PreintegrationOptions FlatOptions() {
  PreintegrationOptions o;
  o.earth.flat_earth = true;
  o.earth.origin = earth::Geodetic{45.0 * kDeg, 10.0 * kDeg, 0.0};
  return o;
}

// Mean of f over [t0, t1] by composite Simpson (16 panels): the exact IMU row of a smooth motion.
Vector3d MeanOver(const std::function<Vector3d(double)>& f, double t0, double t1) {
  const int n = 16;
  const double h = (t1 - t0) / n;
  Vector3d s = f(t0) + f(t1);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(t0 + i * h);
  return s * h / 3.0 / (t1 - t0);
}

// A vessel in waves, in closed form: NED track in the tangent plane at `origin` (5 m/s north,
// 2 m/s east, sway and heave oscillations), attitude R_nb = Exp(phi(t)) R0 with roll, pitch and
// yaw oscillations. Full model: r_e = r0 + C_en p_n on the rotating Earth with normal gravity;
// flat: p_n itself with constant gravity. Readings from the definitions:
//   w_b = R_nb^T Jl(phi) phi' (+ R_eb^T w_ie),  f_b = R_eb^T (a_e + 2 w_ie x v_e - g_e(r_e)).
struct WaveMotion {
  bool flat = false;
  double gravity_flat = 9.80665;  // m/s^2, flat model only
  earth::Geodetic origin{45.0 * kDeg, 10.0 * kDeg, 0.0};
  Matrix3d R0 = so3::MatrixFromEuler(30.0 * kDeg, 1.0 * kDeg, -2.0 * kDeg);
  double amp = 1.0;  // scales the angular oscillations

  Matrix3d C_en() const {
    return flat ? Matrix3d::Identity() : earth::RotationEcefFromNed(origin.lat, origin.lon);
  }
  Vector3d r0() const { return flat ? Vector3d::Zero() : earth::GeodeticToEcef(origin); }
  Vector3d w_ie() const { return flat ? Vector3d::Zero() : Vector3d(0, 0, earth::wgs84::kOmegaIe); }
  Vector3d p_n(double t) const {
    return Vector3d(5.0 * t, 2.0 * t + 0.3 * std::sin(0.8 * t), -0.2 * std::sin(0.9 * t + 0.3));
  }
  Vector3d v_n(double t) const {
    return Vector3d(5.0, 2.0 + 0.24 * std::cos(0.8 * t), -0.18 * std::cos(0.9 * t + 0.3));
  }
  Vector3d a_n(double t) const {
    return Vector3d(0.0, -0.192 * std::sin(0.8 * t), 0.162 * std::sin(0.9 * t + 0.3));
  }
  Vector3d phi(double t) const {
    return amp * Vector3d(0.15 * std::sin(1.3 * t), 0.1 * std::sin(0.9 * t + 1.0),
                          0.05 * std::sin(0.4 * t));
  }
  Vector3d phi_dot(double t) const {
    return amp * Vector3d(0.195 * std::cos(1.3 * t), 0.09 * std::cos(0.9 * t + 1.0),
                          0.02 * std::cos(0.4 * t));
  }
  Matrix3d R_nb(double t) const { return so3::Exp(phi(t)) * R0; }
  Matrix3d R_eb(double t) const { return C_en() * R_nb(t); }
  Vector3d r_e(double t) const { return r0() + C_en() * p_n(t); }
  Vector3d v_e(double t) const { return C_en() * v_n(t); }
  Vector3d g_e(const Vector3d& r) const {
    return flat ? Vector3d(0.0, 0.0, gravity_flat) : earth::NormalGravityEcef(r);
  }
  Vector3d w_b(double t) const {
    return R_nb(t).transpose() * (so3::LeftJacobian(phi(t)) * phi_dot(t)) +
           R_eb(t).transpose() * w_ie();
  }
  Vector3d f_b(double t) const {
    const Vector3d a_e = C_en() * a_n(t);
    return R_eb(t).transpose() * (a_e + 2.0 * w_ie().cross(v_e(t)) - g_e(r_e(t)));
  }
  ImuState State(double t) const {
    ImuState s;
    s.p_w = r_e(t);
    s.q_wb = so3::QuatFromMatrix(R_eb(t));
    s.v_w = v_e(t);
    return s;
  }
  // Exact increments over (t0, t0 + dt].
  ImuIncrement Increment(double t0, TimeNs dt) const {
    const double t1 = t0 + NsToSeconds(dt);
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = MeanOver([this](double t) { return w_b(t); }, t0, t1) * NsToSeconds(dt);
    inc.dv = MeanOver([this](double t) { return f_b(t); }, t0, t1) * NsToSeconds(dt);
    return inc;
  }
};

void IntegrateMotion(const WaveMotion& m, double t0, double T, TimeNs dt, Preintegrator* pim,
                     const ImuBias& add_bias = {}) {
  const int n = static_cast<int>(std::llround(T / NsToSeconds(dt)));
  for (int k = 0; k < n; ++k) {
    ImuIncrement inc = m.Increment(t0 + k * NsToSeconds(dt), dt);
    inc.dtheta += add_bias.gyro * NsToSeconds(dt);
    inc.dv += add_bias.accel * NsToSeconds(dt);
    pim->Integrate(inc);
  }
}

// --- Flat Earth, constant rate and force: exact -------------------------------------------

TEST(Preintegration, FlatConstantRateAndForceMatchClosedFormAndRk4) {
  const Vector3d w(0.1, -0.2, 0.3), f(0.5, -0.3, -9.7);  // rad/s, m/s^2
  const TimeNs dt = 10'000'000;
  const int n = 100;
  const double T = n * NsToSeconds(dt);
  Preintegrator pim(FlatOptions());
  for (int k = 0; k < n; ++k) {
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = w * NsToSeconds(dt);
    inc.dv = f * NsToSeconds(dt);
    pim.Integrate(inc);
  }
  // Closed form over the whole interval (docs/mechanization.md, step 1).
  const Vector3d theta = w * T;
  const Matrix3d dR = so3::Exp(theta);
  const Vector3d dv = T * so3::LeftJacobian(theta) * f;
  const Vector3d dp = T * T * so3::Gamma2(theta) * f;
  const PreintegratedDeltas& d = pim.deltas();
  EXPECT_EQ(d.dt, n * dt);
  EXPECT_TRUE(MatricesNear(d.dR, dR, 1e-9));
  EXPECT_TRUE(MatricesNear(d.dv, dv, 0.0, 1e-9));
  EXPECT_TRUE(MatricesNear(d.dp, dp, 0.0, 1e-9));

  // Independent reference: RK4 of dR/dt = R [w]x, dv/dt = R f + g, dp/dt = v in the NED plane.
  ImuState si;
  si.p_w = Vector3d(10.0, -20.0, 3.0);
  si.q_wb = so3::QuatFromEuler(0.5, 0.1, -0.2);
  si.v_w = Vector3d(4.0, 1.0, -0.5);
  const Vector3d g = pim.flat_gravity();
  Matrix3d R = si.q_wb.toRotationMatrix();
  Vector3d v = si.v_w, p = si.p_w;
  const int m = 20000;
  const double h = T / m;
  auto deriv = [&](const Matrix3d& Rk, const Vector3d& vk, Matrix3d* dRk, Vector3d* dvk,
                   Vector3d* dpk) {
    *dRk = Rk * so3::Hat(w);
    *dvk = Rk * f + g;
    *dpk = vk;
  };
  for (int k = 0; k < m; ++k) {
    Matrix3d k1R, k2R, k3R, k4R;
    Vector3d k1v, k2v, k3v, k4v, k1p, k2p, k3p, k4p;
    deriv(R, v, &k1R, &k1v, &k1p);
    deriv(R + 0.5 * h * k1R, v + 0.5 * h * k1v, &k2R, &k2v, &k2p);
    deriv(R + 0.5 * h * k2R, v + 0.5 * h * k2v, &k3R, &k3v, &k3p);
    deriv(R + h * k3R, v + h * k3v, &k4R, &k4v, &k4p);
    R += h / 6.0 * (k1R + 2 * k2R + 2 * k3R + k4R);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    p += h / 6.0 * (k1p + 2 * k2p + 2 * k3p + k4p);
  }
  ImuState sj;
  sj.q_wb = so3::QuatFromMatrix(R);
  sj.v_w = v;
  sj.p_w = p;
  const Vector15d res = ImuResidual(pim, si, sj);
  std::printf(
      "[figure] flat constant rate, 1 s at 100 Hz: residual at RK4 truth |rot| %.2e rad, "
      "|vel| %.2e m/s, |pos| %.2e m\n",
      res.segment<3>(0).norm(), res.segment<3>(3).norm(), res.segment<3>(6).norm());
  EXPECT_LT(res.segment<3>(0).norm(), 1e-9);
  EXPECT_LT(res.segment<3>(3).norm(), 1e-9 * dv.norm());
  EXPECT_LT(res.segment<3>(6).norm(), 1e-9 * (p - si.p_w).norm());
}

TEST(Preintegration, SplittingIncrementsChangesNothingForConstantRate) {
  const Vector3d w(0.4, 0.1, -0.3), f(1.0, 0.2, -9.8);
  Preintegrator a(FlatOptions()), b(FlatOptions());
  ImuIncrement inc;
  inc.dt = 20'000'000;
  inc.dtheta = w * 0.02;
  inc.dv = f * 0.02;
  for (int k = 0; k < 50; ++k) {
    a.Integrate(inc);
    b.Integrate(inc.Part(5'000'000));
    b.Integrate(inc.Part(15'000'000));
  }
  EXPECT_TRUE(MatricesNear(a.deltas().dR, b.deltas().dR, 1e-13));
  EXPECT_TRUE(MatricesNear(a.deltas().dv, b.deltas().dv, 1e-12));
  EXPECT_TRUE(MatricesNear(a.deltas().dp, b.deltas().dp, 1e-12));
}

// Extra white noise per interval (the unmodelled errors', core/noise.h): the same on every axis
// it equals a larger density; on one axis, without rotation, the attitude variance grows by it
// on that axis alone (closed form: (N^2 + q_i) T); re-integration keeps it.
TEST(Preintegration, ExtraNoiseIsADensityPerAxis) {
  PreintegrationOptions o = FlatOptions();
  o.gyro_noise_density = 1e-3;
  o.accel_noise_density = 2e-3;
  const double qg = 3e-6, qa = 5e-6;  // (rad/s)^2/Hz, (m/s^2)^2/Hz
  PreintegrationOptions wide = o;
  wide.gyro_noise_density = std::sqrt(o.gyro_noise_density * o.gyro_noise_density + qg);
  wide.accel_noise_density = std::sqrt(o.accel_noise_density * o.accel_noise_density + qa);
  Preintegrator a(o), b(wide);
  ImuIncrement inc;
  inc.dt = 10'000'000;
  inc.dtheta = Vector3d(0.4, 0.1, -0.3) * 0.01;
  inc.dv = Vector3d(1.0, 0.2, -9.8) * 0.01;
  for (int k = 0; k < 100; ++k) {
    a.Integrate(inc, Vector3d::Constant(qg), Vector3d::Constant(qa));
    b.Integrate(inc);
  }
  EXPECT_LT((a.covariance() - b.covariance()).norm() / b.covariance().norm(), 1e-12);
  const Matrix9d before = a.covariance();
  a.Relinearize(a.deltas().bias);
  EXPECT_LT((a.covariance() - before).norm() / before.norm(), 1e-14);

  Preintegrator c(o);
  ImuIncrement still;
  still.dt = 10'000'000;
  still.dv = Vector3d(0.0, 0.0, -9.8) * 0.01;
  for (int k = 0; k < 100; ++k) c.Integrate(still, Vector3d(qg, 0.0, 0.0), Vector3d::Zero());
  const double N2 = o.gyro_noise_density * o.gyro_noise_density, T = 1.0;
  EXPECT_NEAR(c.covariance()(0, 0), (N2 + qg) * T, 1e-15);
  EXPECT_NEAR(c.covariance()(1, 1), N2 * T, 1e-15);
  EXPECT_NEAR(c.covariance()(2, 2), N2 * T, 1e-15);
  EXPECT_THROW(c.Integrate(still, Vector3d(-1.0, 0.0, 0.0), Vector3d::Zero()),
               std::invalid_argument);
}

// --- Rotating Earth -----------------------------------------------------------------------

TEST(Preintegration, StationaryOnRotatingEarthHasZeroResidual) {
  const earth::Geodetic where{45.0 * kDeg, 10.0 * kDeg, 20.0};
  ImuState s;
  s.p_w = earth::GeodeticToEcef(where);
  s.q_wb =
      so3::QuatFromMatrix(Matrix3d(earth::RotationEcefFromNed(where.lat, where.lon) *
                                   so3::MatrixFromEuler(30.0 * kDeg, 2.0 * kDeg, -3.0 * kDeg)));
  const Matrix3d R_be = s.q_wb.toRotationMatrix().transpose();
  const Vector3d w_b = R_be * Vector3d(0, 0, earth::wgs84::kOmegaIe);
  const Vector3d f_b = -R_be * earth::NormalGravityEcef(s.p_w);
  Preintegrator pim(PreintegrationOptions{});
  for (int k = 0; k < 100; ++k) {
    ImuIncrement inc;
    inc.dt = 10'000'000;
    inc.dtheta = w_b * 0.01;
    inc.dv = f_b * 0.01;
    pim.Integrate(inc);
  }
  const Vector15d res = ImuResidual(pim, s, s);
  std::printf(
      "[figure] stationary 45 deg, 1 s: residual |rot| %.2e rad, |vel| %.2e m/s, |pos| %.2e m "
      "(Earth rotation turns gravity by %.1e rad over the interval)\n",
      res.segment<3>(0).norm(), res.segment<3>(3).norm(), res.segment<3>(6).norm(),
      earth::wgs84::kOmegaIe * std::cos(where.lat));
  EXPECT_LT(res.segment<3>(0).norm(), 1e-12);
  EXPECT_LT(res.segment<3>(3).norm(), 1e-10);
  EXPECT_LT(res.segment<3>(6).norm(), 1e-10);
}

// Without Earth rotation (earth_rotation = false: ECEF taken as inertial, gravity the normal
// gravity) the same vessel at rest is predicted moving, by what that model leaves out. The gyros
// sense w_b = R^T w and the accelerometers f_b = -R^T g, both constant, so the deltas are exact:
// dR = R^T Exp(w T) R, R dv = -T Jl(w T) g, R dp = -T^2 Gamma2(w T) g; PredictState with E = I,
// Jl = I, Gamma2 = I/2 and g at both ends (g(r_j) differs by 3e-10 m/s^2) then gives
//   attitude  R^T R_j = Exp(R^T w T): an error of w_ie T (7.29e-5 rad for 1 s),
//   velocity  v_j = -T (Jl(w T) - I) g ~= -(T^2 / 2) w x g (2.5e-4 m/s at 45 deg),
//   position  r_j - r = -T^2 (Gamma2(w T) - I/2) g ~= -(T^3 / 6) w x g (8.4e-5 m),
// the last two to first order in w T (the next terms are w T / 3 ~ 2e-5 of them), and the
// residual of the state at rest with itself has the rotation row Log(dR^T) = -R^T w T. Checked
// to 1% of the closed forms; the full model keeps the vessel at rest.
TEST(Preintegration, WithoutEarthRotationAVesselAtRestTurnsWithTheEarth) {
  const earth::Geodetic where{45.0 * kDeg, 10.0 * kDeg, 20.0};
  ImuState s;
  s.p_w = earth::GeodeticToEcef(where);
  const Matrix3d R = earth::RotationEcefFromNed(where.lat, where.lon) *
                     so3::MatrixFromEuler(30.0 * kDeg, 2.0 * kDeg, -3.0 * kDeg);
  s.q_wb = so3::QuatFromMatrix(R);
  const Vector3d w(0, 0, earth::wgs84::kOmegaIe);  // rad/s
  const Vector3d g = earth::NormalGravityEcef(s.p_w);
  PreintegrationOptions ablation;
  ablation.earth_rotation = false;
  Preintegrator pim(ablation), full(PreintegrationOptions{});
  const double T = 1.0;  // s, 100 rows of 10 ms
  for (int k = 0; k < 100; ++k) {
    ImuIncrement inc;
    inc.dt = 10'000'000;
    inc.dtheta = R.transpose() * w * 0.01;
    inc.dv = -R.transpose() * g * 0.01;
    pim.Integrate(inc);
    full.Integrate(inc);
  }
  const ImuState p = PredictState(pim, s);
  const Vector3d att = so3::Log(Matrix3d(R.transpose() * p.q_wb.toRotationMatrix()));
  const Vector3d att_expected = R.transpose() * w * T;
  const Vector3d vel_expected = -0.5 * T * T * w.cross(g);
  const Vector3d pos_expected = -T * T * T / 6.0 * w.cross(g);
  const Vector15d res = ImuResidual(pim, s, s);
  std::printf(
      "[figure] at rest 45 deg, 1 s, no Earth rotation: predicted attitude error %.4e rad "
      "(w_ie T %.4e), velocity %.3e m/s (closed form %.3e), position %.3e m (%.3e); relative "
      "differences from the closed forms %.1e, %.1e, %.1e; residual rotation row %.4e rad\n",
      att.norm(), earth::wgs84::kOmegaIe * T, p.v_w.norm(), vel_expected.norm(),
      (p.p_w - s.p_w).norm(), pos_expected.norm(),
      (att - att_expected).norm() / att_expected.norm(),
      (p.v_w - vel_expected).norm() / vel_expected.norm(),
      (p.p_w - s.p_w - pos_expected).norm() / pos_expected.norm(), res.head<3>().norm());
  EXPECT_NEAR(att.norm(), earth::wgs84::kOmegaIe * T, 0.01 * earth::wgs84::kOmegaIe * T);
  EXPECT_LT((att - att_expected).norm(), 0.01 * att_expected.norm());
  EXPECT_LT((p.v_w - vel_expected).norm(), 0.01 * vel_expected.norm());
  EXPECT_LT((p.p_w - s.p_w - pos_expected).norm(), 0.01 * pos_expected.norm());
  EXPECT_NEAR(res.head<3>().norm(), earth::wgs84::kOmegaIe * T, 0.01 * earth::wgs84::kOmegaIe * T);
  EXPECT_LT((res.head<3>() + att_expected).norm(), 0.01 * att_expected.norm());
  // The full model: at rest to rounding.
  const ImuState q = PredictState(full, s);
  EXPECT_LT(so3::Log(Matrix3d(R.transpose() * q.q_wb.toRotationMatrix())).norm(), 1e-12);
  EXPECT_LT(q.v_w.norm(), 1e-10);
  EXPECT_LT((q.p_w - s.p_w).norm(), 1e-8);
}

// Residual of the true states over 1 s of wave motion at 50..400 Hz: second order in the sample
// interval (each sample is integrated exactly for a constant rate and force; the varying rate
// leaves the coning and sculling terms, O(dt^3) per sample).
TEST(Preintegration, WaveMotionResidualConvergesAtSecondOrderInEcef) {
  WaveMotion m;
  const double t0 = 3.0, T = 1.0;
  const int rates[4] = {50, 100, 200, 400};
  double e[3][4];
  for (int k = 0; k < 4; ++k) {
    Preintegrator pim(PreintegrationOptions{});
    IntegrateMotion(m, t0, T, kNsPerSecond / rates[k], &pim);
    const Vector15d res = ImuResidual(pim, m.State(t0), m.State(t0 + T));
    for (int c = 0; c < 3; ++c) e[c][k] = res.segment<3>(3 * c).norm();
    std::printf(
        "[figure] wave motion ECEF, 1 s factor at %3d Hz: residual |rot| %.3e rad, |vel| %.3e m/s, "
        "|pos| %.3e m\n",
        rates[k], e[0][k], e[1][k], e[2][k]);
  }
  const char* names[3] = {"rotation", "velocity", "position"};
  for (int c = 0; c < 3; ++c) {
    const double o1 = std::log2(e[c][0] / e[c][1]), o2 = std::log2(e[c][1] / e[c][2]),
                 o3 = std::log2(e[c][2] / e[c][3]);
    std::printf(
        "[figure] convergence order of the %s residual: %.2f (50->100), %.2f (100->200), "
        "%.2f (200->400 Hz)\n",
        names[c], o1, o2, o3);
    EXPECT_NEAR(o1, 2.0, 0.25) << names[c];
    EXPECT_NEAR(o2, 2.0, 0.25) << names[c];
    EXPECT_NEAR(o3, 2.0, 0.25) << names[c];
  }
  // And small in absolute terms at 100 Hz, against the noise of a 1 s factor with a good MEMS
  // IMU (1e-4 rad, 1e-3 m/s).
  EXPECT_LT(e[0][1], 1e-6);
  EXPECT_LT(e[1][1], 1e-4);
}

// Why the per-sample kernels matter: the first-order integrator that rotates each sample's
// force by the attitude at the start of its interval (dv += dR f dt, dp += dv dt + dR f dt^2/2,
// as in GTSAM-style code) is wrong by ~1/2 w x f dt per step, which does not average out in
// waves. Its velocity error over the same 1 s at 100 Hz, against our residual, in units of the
// velocity sigma of a 1 s factor with a 1e-3 m/s/sqrt(s) accelerometer.
TEST(Preintegration, StartOfSampleIntegratorIsFarWorseInWaves) {
  WaveMotion m;
  const double t0 = 3.0, T = 1.0;
  const TimeNs dt = 10'000'000;
  Preintegrator pim(PreintegrationOptions{});
  IntegrateMotion(m, t0, T, dt, &pim);
  Matrix3d R = Matrix3d::Identity();
  Vector3d v = Vector3d::Zero();
  for (const ImuIncrement& inc : pim.increments()) {
    v += R * inc.dv;
    R = R * so3::Exp(inc.dtheta);
  }
  // Our velocity delta is within 2e-5 m/s of the truth (convergence test), so the difference
  // is the naive integrator's error.
  const double naive = (v - pim.deltas().dv).norm();
  const double ours = ImuResidual(pim, m.State(t0), m.State(t0 + T)).segment<3>(3).norm();
  const double sigma_v = 1e-3 * std::sqrt(T);
  std::printf(
      "[figure] 1 s at 100 Hz in waves: start-of-sample integrator velocity error %.2e m/s "
      "(%.2f sigma), ours %.2e m/s (%.3f sigma)\n",
      naive, naive / sigma_v, ours, ours / sigma_v);
  EXPECT_GT(naive, 20.0 * ours);
}

// What is left when the sample interval goes to zero: the gravitation interpolation (G_e linear
// in time between the states), by Richardson extrapolation of the residual vectors at 200 and
// 400 Hz (r(0) ~= (4 r(h/2) - r(h)) / 3 for an O(h^2) error). Expected ~T^3/12 |grad G| |a_e|
// in velocity (|a_e| ~ 0.25 m/s^2 here), growing as T^3.
TEST(Preintegration, GravityInterpolationErrorIsSmall) {
  WaveMotion m;
  const double t0 = 3.0;
  for (const double T : {1.0, 4.0}) {
    Vector15d r[2];
    for (int k = 0; k < 2; ++k) {
      Preintegrator pim(PreintegrationOptions{});
      IntegrateMotion(m, t0, T, kNsPerSecond / (200 << k), &pim);
      r[k] = ImuResidual(pim, m.State(t0), m.State(t0 + T));
    }
    const Vector15d r0 = (4.0 * r[1] - r[0]) / 3.0;
    std::printf(
        "[figure] rate-independent residual (gravity interpolation), %.0f s factor: |vel| %.2e "
        "m/s, "
        "|pos| %.2e m (|rot| %.1e rad)\n",
        T, r0.segment<3>(3).norm(), r0.segment<3>(6).norm(), r0.head<3>().norm());
    EXPECT_LT(r0.segment<3>(3).norm(), 2e-7 * T * T * T);
    EXPECT_LT(r0.segment<3>(6).norm(), 2e-7 * T * T * T * T);
    EXPECT_LT(r0.head<3>().norm(), 1e-12);
  }
}

// The same motion in flat-Earth mode: no gravity approximation at all, so the residual at the
// true states is the integrator's alone.
TEST(Preintegration, WaveMotionResidualConvergesAtSecondOrderFlat) {
  WaveMotion m;
  m.flat = true;
  PreintegrationOptions o = FlatOptions();
  o.earth.flat_gravity = m.gravity_flat;
  const double t0 = 3.0, T = 1.0;
  double ev[2];
  for (int k = 0; k < 2; ++k) {
    Preintegrator pim(o);
    IntegrateMotion(m, t0, T, kNsPerSecond / (100 << k), &pim);
    ev[k] = ImuResidual(pim, m.State(t0), m.State(t0 + T)).segment<6>(3).norm();
  }
  std::printf(
      "[figure] wave motion flat, 1 s: |vel, pos residual| %.3e (100 Hz), %.3e (200 Hz), order "
      "%.2f\n",
      ev[0], ev[1], std::log2(ev[0] / ev[1]));
  EXPECT_NEAR(std::log2(ev[0] / ev[1]), 2.0, 0.25);
}

// --- Bias Jacobians -------------------------------------------------------------------------

// Error of the first-order bias correction against re-integration at the perturbed bias.
double FirstOrderError(const Preintegrator& pim, const ImuBias& b) {
  Preintegrator fresh(pim.options(), b);
  for (const ImuIncrement& inc : pim.increments()) fresh.Integrate(inc);
  const DeltaRvp c = pim.deltas().Corrected(b);
  const PreintegratedDeltas& r = fresh.deltas();
  Eigen::Matrix<double, 9, 1> e;
  e << so3::Log(Matrix3d(r.dR.transpose() * c.dR)), c.dv - r.dv, c.dp - r.dp;
  return e.norm();
}

TEST(Preintegration, BiasJacobiansAreFirstOrderExact) {
  WaveMotion m;
  m.amp = 3.0;  // stronger rotation: larger second-order terms to see
  PreintegrationOptions o;
  o.gyro_bias_reintegration_threshold = std::numeric_limits<double>::infinity();
  o.accel_bias_reintegration_threshold = std::numeric_limits<double>::infinity();
  ImuBias b0;
  b0.gyro = Vector3d(2e-3, -1e-3, 3e-3);
  b0.accel = Vector3d(0.05, -0.02, 0.03);
  Preintegrator pim(o, b0);
  IntegrateMotion(m, 1.0, 2.0, 10'000'000, &pim, b0);
  const Vector3d dir_g = Vector3d(1.0, -2.0, 0.5).normalized(),
                 dir_a = Vector3d(-0.3, 1.0, 2.0).normalized();
  auto perturbed = [&](double eps_g, double eps_a) {
    ImuBias b = b0;
    b.gyro += eps_g * dir_g;
    b.accel += eps_a * dir_a;
    return b;
  };
  // Gyro bias: the deltas are nonlinear in it, so the error must fall 4x when the step halves.
  const double eg1 = FirstOrderError(pim, perturbed(1e-2, 0.0)),
               eg2 = FirstOrderError(pim, perturbed(5e-3, 0.0));
  // Both together (the cross terms are second order too).
  const double ec1 = FirstOrderError(pim, perturbed(1e-2, 0.1)),
               ec2 = FirstOrderError(pim, perturbed(5e-3, 0.05));
  // Accelerometer bias alone: the deltas are linear in it, the correction is exact.
  const double ea = FirstOrderError(pim, perturbed(0.0, 0.1));
  std::printf(
      "[figure] bias correction vs re-integration, 2 s: gyro 1e-2 -> %.3e, 5e-3 -> %.3e (ratio "
      "%.2f); "
      "gyro+accel %.3e -> %.3e (ratio %.2f); accel alone 0.1 m/s^2 -> %.1e\n",
      eg1, eg2, eg1 / eg2, ec1, ec2, ec1 / ec2, ea);
  EXPECT_NEAR(eg1 / eg2, 4.0, 0.4);
  EXPECT_NEAR(ec1 / ec2, 4.0, 0.4);
  EXPECT_LT(ea, 1e-11);
}

TEST(Preintegration, LinearizationReintegratesBeyondTheThreshold) {
  WaveMotion m;
  PreintegrationOptions o;
  o.gyro_bias_reintegration_threshold = 1e-3;
  Preintegrator pim(o);
  IntegrateMotion(m, 0.0, 1.0, 10'000'000, &pim);
  ImuBias near, far;
  near.gyro = Vector3d(5e-4, 0, 0);
  far.gyro = Vector3d(0, 2e-3, 0);
  bool re = true;
  const PreintegratedDeltas dn = pim.Linearization(near, &re);
  EXPECT_FALSE(re);
  EXPECT_TRUE(MatricesNear(dn.dp, pim.deltas().dp, 0.0));
  const PreintegratedDeltas df = pim.Linearization(far, &re);
  EXPECT_TRUE(re);
  Preintegrator fresh(o, far);
  for (const ImuIncrement& inc : pim.increments()) fresh.Integrate(inc);
  EXPECT_TRUE(MatricesNear(df.dR, fresh.deltas().dR, 1e-15));
  EXPECT_TRUE(MatricesNear(df.dp, fresh.deltas().dp, 1e-15));
  EXPECT_TRUE(MatricesNear(df.J_bias, fresh.deltas().J_bias, 1e-15));
  // Relinearize moves the stored point.
  pim.Relinearize(far);
  EXPECT_TRUE(MatricesNear(pim.deltas().dv, fresh.deltas().dv, 1e-15));
  EXPECT_TRUE(MatricesNear(pim.covariance(), fresh.covariance(), 1e-20));
}

// --- Covariance: Monte Carlo ----------------------------------------------------------------

// Standard normal from the shared engine (Box-Muller: std::normal_distribution is not the same
// on every standard library).
struct Gauss {
  test::Random rng;
  explicit Gauss(std::uint64_t seed) : rng(seed) {}
  double operator()() {
    const double u1 = rng.Uniform(0.0, 1.0), u2 = rng.Uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2);
  }
  Vector3d Vec() { return Vector3d((*this)(), (*this)(), (*this)()); }
};

TEST(Preintegration, MonteCarloCovarianceMatchesPropagated) {
  WaveMotion m;
  PreintegrationOptions o = FlatOptions();
  o.gyro_noise_density = 2e-3;   // rad/s/sqrt(Hz), a MEMS gyro (6.9 deg/sqrt(h))
  o.accel_noise_density = 2e-2;  // m/s^2/sqrt(Hz)
  const TimeNs dt = 10'000'000;
  const int n = 100;  // 1 s at 100 Hz
  std::vector<ImuIncrement> clean;
  for (int k = 0; k < n; ++k) clean.push_back(m.Increment(2.0 + k * 0.01, dt));
  Preintegrator ref(o);
  for (const ImuIncrement& inc : clean) ref.Integrate(inc);
  const Eigen::LLT<Matrix9d> llt(ref.covariance());
  ASSERT_EQ(llt.info(), Eigen::Success);

  const int runs = 10000;
  Gauss gauss(2024);
  const double sg = o.gyro_noise_density * std::sqrt(0.01),
               sa = o.accel_noise_density * std::sqrt(0.01);
  Matrix9d S = Matrix9d::Zero();
  double nees_sum = 0.0;
  for (int r = 0; r < runs; ++r) {
    Preintegrator pim(o);
    for (const ImuIncrement& c : clean) {
      ImuIncrement inc = c;
      inc.dtheta += sg * gauss.Vec();
      inc.dv += sa * gauss.Vec();
      pim.Integrate(inc);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << so3::Log(Matrix3d(ref.deltas().dR.transpose() * pim.deltas().dR)),
        pim.deltas().dv - ref.deltas().dv, pim.deltas().dp - ref.deltas().dp;
    const Eigen::Matrix<double, 9, 1> w = llt.matrixL().solve(e);  // whitened
    S += w * w.transpose();
    nees_sum += w.squaredNorm();
  }
  S /= runs;
  const double nees = nees_sum / runs;
  // Mean of `runs` chi-square(9) draws: 9 +- 2.576 sqrt(18 / runs) at 99%.
  const double half = 2.576 * std::sqrt(18.0 / runs);
  const double dev = (S - Matrix9d::Identity()).cwiseAbs().maxCoeff();
  std::printf(
      "[figure] Monte Carlo, %d runs of 1 s at 100 Hz: average NEES %.3f (99%% bounds %.3f..%.3f, "
      "dof 9); whitened sample covariance max |S - I| = %.3f (sampling sd %.3f)\n",
      runs, nees, 9.0 - half, 9.0 + half, dev, std::sqrt(2.0 / runs));
  EXPECT_NEAR(nees, 9.0, half);
  EXPECT_LT(dev, 5.0 * std::sqrt(2.0 / runs));
}

// --- Residual Jacobians and prediction ------------------------------------------------------

ImuState Perturbed(const ImuState& s, const Eigen::VectorXd& d) {
  ImuState o = s;
  o.p_w += d.segment<3>(0);
  o.q_wb = s.q_wb * so3::ExpQuat(Vector3d(d.segment<3>(3)));
  o.v_w += d.segment<3>(6);
  o.bias.gyro += d.segment<3>(9);
  o.bias.accel += d.segment<3>(12);
  return o;
}

void CheckResidualJacobians(const PreintegrationOptions& o) {
  WaveMotion m;
  m.flat = o.earth.flat_earth;
  test::Random rng(7);
  Preintegrator pim(o);
  IntegrateMotion(m, 0.5, 1.0, 10'000'000, &pim);
  for (int trial = 0; trial < 5; ++trial) {
    ImuState si = m.State(0.5), sj = m.State(1.5);
    // Away from the truth and from the bias linearization point.
    si = Perturbed(
        si, (Vector15d() << rng.UniformVec3(-5, 5), rng.UniformVec3(-0.2, 0.2),
             rng.UniformVec3(-1, 1), rng.UniformVec3(-1e-3, 1e-3), rng.UniformVec3(-0.03, 0.03))
                .finished());
    sj = Perturbed(
        sj, (Vector15d() << rng.UniformVec3(-5, 5), rng.UniformVec3(-0.2, 0.2),
             rng.UniformVec3(-1, 1), rng.UniformVec3(-1e-3, 1e-3), rng.UniformVec3(-0.03, 0.03))
                .finished());
    ImuResidualJacobians J;
    const Vector15d r0 = ImuResidual(pim, pim.deltas(), si, sj, &J);
    // Positions are ~6e6 m: step them by 1 m (scale 1e6 on h = 1e-6) so rounding stays ~1e-9.
    auto scaled = [](const Eigen::VectorXd& d) {
      Eigen::VectorXd s = d;
      s.head<3>() *= 1e6;
      return s;
    };
    const Eigen::MatrixXd Ni = test::NumericalJacobian(
        [&](const Eigen::VectorXd& d) {
          return Eigen::VectorXd(ImuResidual(pim, pim.deltas(), Perturbed(si, scaled(d)), sj) - r0);
        },
        15);
    const Eigen::MatrixXd Nj = test::NumericalJacobian(
        [&](const Eigen::VectorXd& d) {
          return Eigen::VectorXd(ImuResidual(pim, pim.deltas(), si, Perturbed(sj, scaled(d))) - r0);
        },
        15);
    Matrix15d Ai = J.J_i, Aj = J.J_j;
    Eigen::MatrixXd Nis = Ni, Njs = Nj;
    Nis.leftCols<3>() /= 1e6;
    Njs.leftCols<3>() /= 1e6;
    EXPECT_TRUE(MatricesNear(Ai, Nis, 2e-8, 1e-7)) << "state i, trial " << trial;
    EXPECT_TRUE(MatricesNear(Aj, Njs, 2e-8, 1e-7)) << "state j, trial " << trial;
  }
}

TEST(Preintegration, ResidualJacobiansMatchCentralDifferencesEcef) { CheckResidualJacobians({}); }
TEST(Preintegration, ResidualJacobiansMatchCentralDifferencesFlat) {
  CheckResidualJacobians(FlatOptions());
}

// Without Earth rotation: E = I, W = 0 and the gradient of the normal gravity, dG/dr - W W. The
// shared check's 2e-8 cannot see that centrifugal part (W^2 = 5.3e-9 1/s^2, T Gamma2 W W =
// 2.7e-9 in the velocity-by-position blocks), so with the exact (numerical) gradient those blocks
// are checked again to 1e-12 (the differences' rounding is ~1e-15 at a 1 m step).
TEST(Preintegration, ResidualJacobiansMatchCentralDifferencesWithoutEarthRotation) {
  PreintegrationOptions o;
  o.earth_rotation = false;
  CheckResidualJacobians(o);
  o.gravity_gradient = GravityGradient::kNumerical;
  WaveMotion m;
  Preintegrator pim(o);
  IntegrateMotion(m, 0.5, 1.0, 10'000'000, &pim);
  const ImuState si = m.State(0.5), sj = m.State(1.5);
  ImuResidualJacobians J;
  const Vector15d r0 = ImuResidual(pim, pim.deltas(), si, sj, &J);
  const auto moved = [](ImuState s, const Eigen::VectorXd& d) {
    s.p_w += Vector3d(d);
    return s;
  };
  const Eigen::MatrixXd Ni = test::NumericalJacobian(
      [&](const Eigen::VectorXd& d) {
        return Eigen::VectorXd(
            (ImuResidual(pim, pim.deltas(), moved(si, d), sj) - r0).segment<3>(3));
      },
      3, 1.0);
  const Eigen::MatrixXd Nj = test::NumericalJacobian(
      [&](const Eigen::VectorXd& d) {
        return Eigen::VectorXd(
            (ImuResidual(pim, pim.deltas(), si, moved(sj, d)) - r0).segment<3>(3));
      },
      3, 1.0);
  EXPECT_TRUE(MatricesNear(J.J_i.block<3, 3>(3, 0), Ni, 1e-12));
  EXPECT_TRUE(MatricesNear(J.J_j.block<3, 3>(3, 0), Nj, 1e-12));
}

// Flat Earth does not rotate: the option changes nothing there, bit for bit.
TEST(Preintegration, EarthRotationOptionHasNoEffectFlat) {
  PreintegrationOptions off = FlatOptions();
  off.earth_rotation = false;
  WaveMotion m;
  m.flat = true;
  Preintegrator p_on(FlatOptions()), p_off(off);
  IntegrateMotion(m, 0.5, 1.0, 10'000'000, &p_on);
  IntegrateMotion(m, 0.5, 1.0, 10'000'000, &p_off);
  ImuState si = m.State(0.5), sj = m.State(1.5);
  sj.p_w += Vector3d(0.3, -0.2, 0.1);
  ImuResidualJacobians J_on, J_off;
  EXPECT_EQ(ImuResidual(p_on, si, sj, &J_on), ImuResidual(p_off, si, sj, &J_off));
  EXPECT_EQ(J_on.J_i, J_off.J_i);
  EXPECT_EQ(J_on.J_j, J_off.J_j);
  const ImuState a = PredictState(p_on, si), b = PredictState(p_off, si);
  EXPECT_EQ(a.p_w, b.p_w);
  EXPECT_EQ(a.v_w, b.v_w);
  EXPECT_EQ(a.q_wb.coeffs(), b.q_wb.coeffs());
}

TEST(Preintegration, GravitationGradientMatchesCentralDifferences) {
  for (const earth::Geodetic& g :
       {earth::Geodetic{0.0, 0.3, 0.0}, earth::Geodetic{45.0 * kDeg, -2.0, 500.0},
        earth::Geodetic{89.0 * kDeg, 1.0, 10000.0}}) {
    const Vector3d r = earth::GeodeticToEcef(g);
    Matrix3d grad, grad_num;
    GravitationEcef(r, &grad);
    GravitationEcef(r, &grad_num, GravityGradient::kNumerical);
    // Independent: the shared central-difference helper with a 1 m step.
    const Eigen::MatrixXd N = test::NumericalJacobian(
        [&](const Eigen::VectorXd& d) {
          return Eigen::VectorXd(GravitationEcef(r + 1e6 * Vector3d(d)));
        },
        3);
    std::printf(
        "[figure] gravitation gradient at lat %.0f deg, h %.0f m: |J2 - numerical| %.1e 1/s^2 "
        "(of %.1e)\n",
        g.lat / kDeg, g.h, (grad - N / 1e6).cwiseAbs().maxCoeff(), grad.cwiseAbs().maxCoeff());
    // J2 only: the normal field's higher zonal terms leave ~1e-10 1/s^2.
    EXPECT_TRUE(MatricesNear(grad, N / 1e6, 2e-10)) << "lat " << g.lat;
    EXPECT_TRUE(MatricesNear(grad_num, N / 1e6, 1e-13)) << "lat " << g.lat;
  }
}

TEST(Preintegration, PredictionHasZeroResidual) {
  for (const bool flat : {false, true}) {
    WaveMotion m;
    m.flat = flat;
    const PreintegrationOptions o = flat ? FlatOptions() : PreintegrationOptions{};
    Preintegrator pim(o);
    IntegrateMotion(m, 0.0, 2.0, 10'000'000, &pim);
    ImuState si = m.State(0.0);
    si.bias.gyro = Vector3d(1e-4, 2e-4, -1e-4);
    si.bias.accel = Vector3d(0.01, 0.0, -0.02);
    const ImuState sj = PredictState(pim, si);
    const Vector15d r = ImuResidual(pim, si, sj);
    EXPECT_LT(r.head<3>().norm(), 1e-13) << flat;
    EXPECT_LT(r.segment<3>(3).norm(), 1e-11) << flat;
    EXPECT_LT(r.segment<3>(6).norm(), 1e-9) << flat;
    EXPECT_EQ(r.tail<6>().norm(), 0.0);
  }
}

TEST(Preintegration, ValidateRejectsBadOptions) {
  PreintegrationOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.gyro_noise_density = -1.0;
  EXPECT_NE(o.Validate(), "");
  EXPECT_THROW(Preintegrator{o}, std::invalid_argument);
  o = PreintegrationOptions{};
  o.accel_bias_reintegration_threshold = 0.0;
  EXPECT_NE(o.Validate(), "");
  Preintegrator pim(PreintegrationOptions{});
  ImuIncrement bad;
  EXPECT_THROW(pim.Integrate(bad), std::invalid_argument);
}

TEST(Preintegration, ResidualCovarianceHasBiasRandomWalks) {
  PreintegrationOptions o;
  Preintegrator pim(o);
  WaveMotion m;
  IntegrateMotion(m, 0.0, 2.0, 10'000'000, &pim);
  const Matrix15d C = pim.ResidualCovariance();
  EXPECT_DOUBLE_EQ(C(9, 9), o.gyro_bias_rw_density * o.gyro_bias_rw_density * 2.0);
  EXPECT_DOUBLE_EQ(C(14, 14), o.accel_bias_rw_density * o.accel_bias_rw_density * 2.0);
  EXPECT_EQ((C.topRightCorner<9, 6>().norm()), 0.0);
  // Rotation variance ~ N_g^2 T to first order.
  EXPECT_NEAR(C(0, 0), o.gyro_noise_density * o.gyro_noise_density * 2.0, 1e-3 * C(0, 0));
}

}  // namespace
}  // namespace seanav
