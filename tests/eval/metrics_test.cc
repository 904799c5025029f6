// seanav::eval (errors.h, consistency.h, outages.h, report.h) against independent constructions:
// positions offset with GeographicLib's local Cartesian frame, rotations built with Eigen's
// AngleAxis, hand-computed statistics, chi-square values from tables, Gaussian samples drawn with
// our own Box-Muller, AR(1) sequences.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav_test/numerical.h"

namespace seanav::eval {
namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

// Standard normals by the Box-Muller transform (Box & Muller 1958) on std::mt19937_64, whose
// output the standard fixes (std::normal_distribution's is library-dependent).
class BoxMuller {
 public:
  explicit BoxMuller(std::uint64_t seed) : eng_(seed) {}
  double Normal() {
    if (have_) {
      have_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(eng_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(eng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  Vector3d Normal3() {
    const double a = Normal();
    const double b = Normal();
    const double c = Normal();
    return {a, b, c};
  }

 private:
  std::mt19937_64 eng_;
  bool have_ = false;
  double spare_ = 0.0;
};

Quaterniond Ypr(double yaw, double pitch, double roll) {
  return Quaterniond(AngleAxisd(yaw, Vector3d::UnitZ()) * AngleAxisd(pitch, Vector3d::UnitY()) *
                     AngleAxisd(roll, Vector3d::UnitX()));
}

// A point displaced from `g` by d_n (m north, east, down in the tangent plane at g), by
// GeographicLib (east-north-up local Cartesian frame).
earth::Geodetic DisplaceGeographicLib(const earth::Geodetic& g, const Vector3d& d_n) {
  const GeographicLib::LocalCartesian lc(g.lat / kDeg, g.lon / kDeg, g.h);
  double lat, lon, h;
  lc.Reverse(d_n(1), d_n(0), -d_n(2), lat, lon, h);
  return {lat * kDeg, lon * kDeg, h};
}

EarthModelOptions FlatEarth() {
  EarthModelOptions o;
  o.flat_earth = true;
  o.origin = {59.9 * kDeg, 10.7 * kDeg, 0.0};
  return o;
}

Matrix3d RandomSpd(test::Random* rng, double scale) {
  Matrix3d A;
  for (int i = 0; i < 3; ++i) A.row(i) = rng->UniformVec3(-1, 1).transpose();
  return scale * (A * A.transpose() + 0.3 * Matrix3d::Identity());
}

// ------------------------------------------------------------------------------------------------

TEST(Metrics, KnownPositionVelocityAndAttitudeOffsets) {
  // WGS-84: the estimate at a point, the truth displaced from it by a known NED vector in the
  // tangent plane at the estimate (built with GeographicLib), so dp_n must be that vector.
  const earth::Geodetic est_pos{43.3 * kDeg, -8.4 * kDeg, 12.0};
  const Vector3d d_n(3.0, -4.0, 1.5);
  const Vector3d dv(0.1, -0.2, 0.05);
  const Vector3d phi(0.01, -0.02, 0.03);  // rad
  TruthRecord tr;
  tr.t = SecondsToNs(10.0);
  tr.pos = DisplaceGeographicLib(est_pos, d_n);
  tr.antenna = tr.pos;
  tr.v_n = Vector3d(5.0, 1.0, 0.0);
  const Quaterniond q_est = Ypr(0.7, 0.05, -0.1);
  tr.q_nb = Quaterniond(AngleAxisd(phi.norm(), phi.normalized())) * q_est;  // C_t = Exp(phi) C_e

  Trajectory traj;
  traj.estimator = "test";
  EstimateEpoch e;
  e.t = tr.t;
  e.pos = est_pos;
  e.v_n = tr.v_n - dv;
  e.q_nb = q_est;
  e.has_covariance = true;
  e.P.setIdentity();
  e.P.block<3, 3>(kPos, kPos) = Vector3d(9.0, 16.0, 2.25).asDiagonal();  // NEES_pos = 3
  e.P.block<3, 3>(kVel, kVel) = (dv.cwiseAbs2() / 2.0).asDiagonal();     // NEES_vel = 6
  e.P.block<3, 3>(kAtt, kAtt) = (phi.cwiseAbs2() * 3.0).asDiagonal();    // NEES_att = 1
  traj.epochs.push_back(e);

  const ErrorSeries s = ComputeErrors(traj, {tr});
  ASSERT_EQ(s.epochs.size(), 1u);
  const EpochError& x = s.epochs[0];
  EXPECT_FALSE(x.interpolated);
  EXPECT_TRUE(test::MatricesNear(x.dp_n, d_n, 1e-6));
  EXPECT_NEAR(x.horizontal, 5.0, 1e-6);
  EXPECT_NEAR(x.norm3d, std::sqrt(25.0 + 2.25), 1e-6);
  EXPECT_TRUE(test::MatricesNear(x.dv_n, dv, 1e-12));
  EXPECT_NEAR(x.vel_norm, dv.norm(), 1e-12);
  EXPECT_TRUE(test::MatricesNear(x.phi_n, phi, 1e-12));
  EXPECT_NEAR(x.nees_pos, 3.0, 1e-5);
  EXPECT_NEAR(x.nees_vel, 6.0, 1e-9);
  EXPECT_NEAR(x.nees_att, 1.0, 1e-9);

  // The sign convention: the opposite offset gives the opposite error.
  TruthRecord tr2 = tr;
  tr2.pos = DisplaceGeographicLib(est_pos, -d_n);
  tr2.antenna = tr2.pos;
  EXPECT_TRUE(test::MatricesNear(ComputeErrors(traj, {tr2}).epochs[0].dp_n, -d_n, 1e-6));
}

TEST(Metrics, EulerErrorsWrapAcrossPlusMinus180DegYaw) {
  TruthRecord tr;
  tr.pos = {0.5, 0.2, 0.0};
  tr.antenna = tr.pos;
  tr.q_nb = Ypr(179.0 * kDeg, 0.0, 0.0);
  Trajectory traj;
  EstimateEpoch e;
  e.pos = tr.pos;
  e.q_nb = Ypr(-179.0 * kDeg, 0.0, 0.0);
  traj.epochs.push_back(e);
  const EpochError x = ComputeErrors(traj, {tr}).epochs[0];
  EXPECT_NEAR(x.yaw, -2.0 * kDeg, 1e-12);  // 179 - (-179) = 358 deg -> -2 deg
  EXPECT_NEAR(x.roll, 0.0, 1e-12);
  EXPECT_NEAR(x.pitch, 0.0, 1e-12);
  EXPECT_TRUE(test::MatricesNear(x.phi_n, Vector3d(0, 0, -2.0 * kDeg), 1e-12));

  // And the other way, with roll and pitch offsets: true yaw -178, estimate 177 -> +5 deg.
  tr.q_nb = Ypr(-178.0 * kDeg, 2.0 * kDeg, -30.0 * kDeg);
  traj.epochs[0].q_nb = Ypr(177.0 * kDeg, 1.5 * kDeg, -29.0 * kDeg);
  const EpochError y = ComputeErrors(traj, {tr}).epochs[0];
  EXPECT_NEAR(y.yaw, 5.0 * kDeg, 1e-12);
  EXPECT_NEAR(y.pitch, 0.5 * kDeg, 1e-12);
  EXPECT_NEAR(y.roll, -1.0 * kDeg, 1e-12);
  // Roll across its wrap too: true 179, estimate -179.5 -> -1.5 deg.
  tr.q_nb = Ypr(0.0, 0.0, 179.0 * kDeg);
  traj.epochs[0].q_nb = Ypr(0.0, 0.0, -179.5 * kDeg);
  const EpochError z = ComputeErrors(traj, {tr}).epochs[0];
  EXPECT_NEAR(z.roll, -1.5 * kDeg, 1e-12);
  EXPECT_TRUE(test::MatricesNear(z.phi_n, Vector3d(-1.5 * kDeg, 0, 0), 1e-12));
}

TEST(Metrics, AntennaPositionsAreScoredAgainstTheAntennaTruth) {
  TruthRecord tr;
  tr.pos = {0.6, 0.1, 5.0};
  tr.antenna = DisplaceGeographicLib(tr.pos, Vector3d(1.0, 2.0, -3.0));
  Trajectory traj;
  traj.antenna_positions = true;
  traj.has_velocity = false;
  traj.has_attitude = false;
  EstimateEpoch e;
  e.pos = DisplaceGeographicLib(tr.antenna, Vector3d(-0.5, 0.25, 0.0));  // truth is +0.5, -0.25
  e.has_covariance = true;
  e.P.setIdentity();
  traj.epochs.push_back(e);
  const ErrorSeries s = ComputeErrors(traj, {tr});
  const EpochError& x = s.epochs[0];
  EXPECT_TRUE(s.antenna_positions);
  EXPECT_TRUE(test::MatricesNear(x.dp_n, Vector3d(0.5, -0.25, 0.0), 1e-6));
  EXPECT_NEAR(x.nees_pos, 0.3125, 1e-6);
  // Absent parts are NaN, also in the summary (n = 0).
  EXPECT_TRUE(std::isnan(x.vel_norm) && std::isnan(x.nees_vel));
  EXPECT_TRUE(std::isnan(x.yaw) && std::isnan(x.phi_n(0)) && std::isnan(x.nees_att));
  const Summary sum = Summarize(s);
  EXPECT_EQ(sum.vel3d.n, 0u);
  EXPECT_EQ(sum.yaw.n, 0u);
  EXPECT_TRUE(std::isnan(sum.mean_nees_att));
  EXPECT_EQ(sum.n_nees_pos, 1u);
  // No covariance: NEES NaN.
  traj.epochs[0].has_covariance = false;
  EXPECT_TRUE(std::isnan(ComputeErrors(traj, {tr}).epochs[0].nees_pos));
}

TEST(Metrics, Mahalanobis2IsNaNForANonPositiveDefiniteBlock) {
  EXPECT_NEAR(Mahalanobis2(Vector3d(1, 2, 2), Matrix3d::Identity()), 9.0, 1e-15);
  EXPECT_TRUE(std::isnan(Mahalanobis2(Vector3d(1, 2, 2), Matrix3d::Zero())));
  EXPECT_TRUE(std::isnan(Mahalanobis2(Vector3d(1, 2, 2), Vector3d(1, -1, 1).asDiagonal())));
}

// Truth rows at 1 s along a flat-Earth track and an estimator whose position, velocity and
// attitude errors are drawn from N(0, P) with the P it reports (scale = 1), or with a P that is
// `scale` times the true covariance.
struct GaussianRun {
  std::vector<TruthRecord> truth;
  Trajectory traj;
};

GaussianRun MakeGaussianRun(std::uint64_t seed, int epochs, const Matrix3d& Pp, const Matrix3d& Pv,
                            const Matrix3d& Pa, double reported_scale) {
  const EarthModelOptions flat = FlatEarth();
  const earth::LocalNed plane(flat.origin);
  BoxMuller rng(seed);
  const Matrix3d Lp = Pp.llt().matrixL(), Lv = Pv.llt().matrixL(), La = Pa.llt().matrixL();
  GaussianRun run;
  run.traj.estimator = "gauss";
  for (int i = 0; i < epochs; ++i) {
    TruthRecord tr;
    tr.t = SecondsToNs(i * 1.0);
    const Vector3d p(3.0 * i, -1.0 * i, 0.1 * std::sin(0.1 * i));
    tr.pos = plane.FromNed(p);
    tr.antenna = tr.pos;
    tr.v_n = Vector3d(3.0, -1.0, 0.0);
    tr.q_nb = Ypr(0.3 + 0.01 * i, 0.02, -0.05);
    run.truth.push_back(tr);
    const Vector3d ep = Lp * rng.Normal3(), ev = Lv * rng.Normal3(), ea = La * rng.Normal3();
    EstimateEpoch e;
    e.t = tr.t;
    e.pos = plane.FromNed(p - ep);
    e.v_n = tr.v_n - ev;
    e.q_nb = Quaterniond(AngleAxisd(ea.norm(), ea.normalized())).conjugate() * tr.q_nb;
    e.has_covariance = true;
    e.P.setIdentity();
    e.P.block<3, 3>(kPos, kPos) = reported_scale * Pp;
    e.P.block<3, 3>(kVel, kVel) = reported_scale * Pv;
    e.P.block<3, 3>(kAtt, kAtt) = reported_scale * Pa;
    run.traj.epochs.push_back(e);
  }
  return run;
}

TEST(Metrics, NeesOfGaussianErrorsHasMean3) {
  test::Random r(7);
  const Matrix3d Pp = RandomSpd(&r, 4.0), Pv = RandomSpd(&r, 0.01), Pa = RandomSpd(&r, 1e-4);
  const int n = 20000;
  const GaussianRun run = MakeGaussianRun(11, n, Pp, Pv, Pa, 1.0);
  const ErrorSeries s = ComputeErrors(run.traj, run.truth, FlatEarth());
  const Summary sum = Summarize(s);
  // The mean of n chi-square(3) values has standard deviation sqrt(6 / n) = 0.017: 4 sigma.
  const double tol = 4.0 * std::sqrt(6.0 / n);
  EXPECT_EQ(sum.n_nees_pos, static_cast<std::size_t>(n));
  EXPECT_NEAR(sum.mean_nees_pos, 3.0, tol);
  EXPECT_NEAR(sum.mean_nees_vel, 3.0, tol);
  // Attitude: errors up to ~0.03 rad, where Log(Exp(phi)) == phi to rounding.
  EXPECT_NEAR(sum.mean_nees_att, 3.0, tol);
  // An estimator reporting half the covariance: mean NEES 6, far outside.
  const GaussianRun over = MakeGaussianRun(11, 2000, Pp, Pv, Pa, 0.5);
  EXPECT_NEAR(Summarize(ComputeErrors(over.traj, over.truth, FlatEarth())).mean_nees_pos, 6.0, 0.4);
}

TEST(Metrics, ChiSquareBoundsOfTheAverage) {
  const Interval b50 = ChiSquareAverageBounds(3, 50);
  EXPECT_NEAR(b50.lo, 2.36, 0.005);
  EXPECT_NEAR(b50.hi, 3.72, 0.005);
  const Interval b1 = ChiSquareAverageBounds(3, 1);
  EXPECT_NEAR(b1.lo, 0.216, 0.0005);  // chi2inv(0.025, 3) = 0.2158 (tables)
  EXPECT_NEAR(b1.hi, 9.35, 0.005);    // chi2inv(0.975, 3) = 9.348
  EXPECT_THROW(ChiSquareAverageBounds(3, 0), std::invalid_argument);
  EXPECT_THROW(ChiSquareAverageBounds(3, 5, 1.0), std::invalid_argument);
}

TEST(Metrics, MonteCarloAverageNeesIsInsideTheBoundsForAConsistentEstimator) {
  test::Random r(8);
  const Matrix3d Pp = RandomSpd(&r, 1.0), Pv = RandomSpd(&r, 0.04), Pa = RandomSpd(&r, 1e-4);
  const int runs = 50, epochs = 400;
  std::vector<ErrorSeries> good, bad;
  for (int k = 0; k < runs; ++k) {
    const GaussianRun g = MakeGaussianRun(1000 + k, epochs, Pp, Pv, Pa, 1.0);
    good.push_back(ComputeErrors(g.traj, g.truth, FlatEarth()));
    const GaussianRun b = MakeGaussianRun(1000 + k, epochs, Pp, Pv, Pa, 0.6);
    bad.push_back(ComputeErrors(b.traj, b.truth, FlatEarth()));
  }
  const MonteCarloResult mc = AggregateRuns(good);
  EXPECT_EQ(mc.runs, 50u);
  EXPECT_EQ(mc.t.size(), static_cast<std::size_t>(epochs));
  EXPECT_NEAR(mc.bounds.lo, 2.36, 0.005);
  // Each per-epoch average is inside with probability 0.95; over 400 epochs the fraction has a
  // standard deviation of 0.011.
  for (const AverageNees* a : {&mc.pos, &mc.vel, &mc.att}) {
    EXPECT_EQ(a->n_finite, static_cast<std::size_t>(epochs));
    EXPECT_NEAR(a->frac_inside, 0.95, 0.045);
    EXPECT_NEAR(a->overall_mean, 3.0, 0.05);
  }
  EXPECT_EQ(mc.pooled.runs, 50u);
  EXPECT_EQ(mc.pooled.epochs, static_cast<std::size_t>(runs * epochs));
  // Over-confident by 1/0.6: averages near 5 (sd 0.58), above the upper bound 3.72 in 98%.
  const MonteCarloResult mb = AggregateRuns(bad);
  EXPECT_LT(mb.pos.frac_inside, 0.1);
  EXPECT_LT(mb.att.frac_inside, 0.1);

  // Different time grids are refused.
  std::vector<ErrorSeries> mixed = good;
  mixed[3].epochs[10].t += 1;
  EXPECT_THROW(AggregateRuns(mixed), std::invalid_argument);
  mixed = good;
  mixed[4].epochs.pop_back();
  EXPECT_THROW(AggregateRuns(mixed), std::invalid_argument);
}

TEST(Metrics, PercentileAndStatsOnAHandComputedSample) {
  // Sorted: 15 20 35 40 50 (n = 5). h = 4 p.
  const std::vector<double> v = {40, 15, 50, 35, 20};
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 15.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.4), 29.0);   // h = 1.6: 20 + 0.6 (35 - 20)
  EXPECT_DOUBLE_EQ(Percentile(v, 0.5), 35.0);   // h = 2
  EXPECT_DOUBLE_EQ(Percentile(v, 0.95), 48.0);  // h = 3.8: 40 + 0.8 (50 - 40)
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 50.0);
  EXPECT_DOUBLE_EQ(Percentile({7.0}, 0.95), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
  EXPECT_THROW(Percentile(v, 1.5), std::invalid_argument);

  // Stats use |x| for max and p95, x^2 for RMS, and skip NaN.
  const Stats s = ComputeStats({3.0, -4.0, std::nan("")});
  EXPECT_EQ(s.n, 2u);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.p95, 3.95);  // sorted |x| = 3, 4; h = 0.95
}

TEST(Metrics, SummaryOfKnownErrors) {
  // Flat Earth, errors north 1, 2, 3, 4 m and east 0: horizontal RMS sqrt(7.5).
  const EarthModelOptions flat = FlatEarth();
  const earth::LocalNed plane(flat.origin);
  std::vector<TruthRecord> truth;
  Trajectory traj;
  traj.estimator = "known";
  for (int i = 0; i < 4; ++i) {
    TruthRecord tr;
    tr.t = SecondsToNs(i);
    tr.pos = plane.FromNed(Vector3d(100.0 * i, 0, 0));
    tr.antenna = tr.pos;
    truth.push_back(tr);
    EstimateEpoch e;
    e.t = tr.t;
    e.pos = plane.FromNed(Vector3d(100.0 * i - (i + 1), 0, 0));
    e.v_n = Vector3d(0, 0, 0.5);
    e.q_nb = Ypr(-0.01 * i, 0.0, 0.0);
    traj.epochs.push_back(e);
  }
  const Summary s = Summarize(ComputeErrors(traj, truth, flat));
  EXPECT_EQ(s.epochs, 4u);
  EXPECT_NEAR(s.horizontal.rms, std::sqrt(7.5), 1e-9);
  EXPECT_NEAR(s.horizontal.max, 4.0, 1e-9);
  EXPECT_NEAR(s.horizontal.p95, 3.85, 1e-9);  // h = 2.85: 3 + 0.85
  EXPECT_NEAR(s.north.rms, std::sqrt(7.5), 1e-9);
  EXPECT_NEAR(s.east.max, 0.0, 1e-9);
  EXPECT_NEAR(s.vel3d.rms, 0.5, 1e-12);
  EXPECT_NEAR(s.yaw.rms, 0.01 * std::sqrt(3.5), 1e-12);  // 0, .01, .02, .03 rad
  EXPECT_TRUE(std::isnan(s.mean_nees_pos));              // no covariance
  EXPECT_EQ(s.n_nees_pos, 0u);
}

TEST(Metrics, InterpolationReproducesLinearMotionExactly) {
  // WGS-84: straight-line motion in ECEF, constant rate about a fixed axis, linear velocity.
  const Vector3d r0 = earth::GeodeticToEcef(earth::Geodetic{0.8, 0.3, 20.0});
  const Vector3d u(12.0, -7.0, 3.0);               // m/s in ECEF
  const Vector3d w = Vector3d(0.01, -0.02, 0.05);  // rad/s, in n
  const Quaterniond q0 = Ypr(2.5, 0.1, -0.2);
  const Vector3d v0(1, 2, 3), a(0.1, -0.2, 0.3);
  const auto truth_at = [&](double t) {
    TruthRecord r;
    r.t = SecondsToNs(t);
    r.pos = earth::EcefToGeodetic(Vector3d(r0 + u * t));
    r.antenna = earth::EcefToGeodetic(Vector3d(r0 + u * t + Vector3d(0, 0, 5)));
    r.v_n = v0 + a * t;
    r.q_nb = Quaterniond(AngleAxisd(w.norm() * t, w.normalized())) * q0;
    return r;
  };
  const std::vector<TruthRecord> truth = {truth_at(0.0), truth_at(10.0), truth_at(20.0)};
  bool interpolated = false;
  const TruthRecord m = TruthAt(truth, SecondsToNs(13.7), {}, &interpolated);
  const TruthRecord x = truth_at(13.7);
  EXPECT_TRUE(interpolated);
  EXPECT_EQ(m.t, x.t);
  EXPECT_TRUE(test::MatricesNear(earth::GeodeticToEcef(m.pos), earth::GeodeticToEcef(x.pos), 1e-6));
  EXPECT_TRUE(
      test::MatricesNear(earth::GeodeticToEcef(m.antenna), earth::GeodeticToEcef(x.antenna), 1e-6));
  EXPECT_TRUE(test::MatricesNear(m.v_n, x.v_n, 1e-12));
  EXPECT_NEAR(m.q_nb.angularDistance(x.q_nb), 0.0, 1e-12);
  // An exact time match returns the row itself.
  TruthAt(truth, SecondsToNs(10.0), {}, &interpolated);
  EXPECT_FALSE(interpolated);

  // Through ComputeErrors: an estimate equal to the analytic truth has zero error.
  Trajectory traj;
  EstimateEpoch e;
  e.t = x.t;
  e.pos = x.pos;
  e.v_n = x.v_n;
  e.q_nb = x.q_nb;
  traj.epochs.push_back(e);
  const EpochError err = ComputeErrors(traj, truth).epochs[0];
  EXPECT_TRUE(err.interpolated);
  EXPECT_LT(err.norm3d, 1e-6);
  EXPECT_LT(err.dv_n.norm(), 1e-12);
  EXPECT_LT(err.phi_n.norm(), 1e-12);

  // Flat Earth: linear motion in the tangent plane, also tens of km from the origin.
  const EarthModelOptions flat = FlatEarth();
  const earth::LocalNed plane(flat.origin);
  const Vector3d p0(20000.0, -35000.0, -10.0), vp(8.0, 3.0, 0.01);
  std::vector<TruthRecord> ft;
  for (double t : {0.0, 1.0, 2.0}) {
    TruthRecord r;
    r.t = SecondsToNs(t);
    r.pos = plane.FromNed(p0 + vp * t);
    r.antenna = r.pos;
    ft.push_back(r);
  }
  const TruthRecord fm = TruthAt(ft, SecondsToNs(1.25), flat);
  EXPECT_TRUE(test::MatricesNear(plane.ToNed(fm.pos), p0 + vp * 1.25, 1e-6));

  // The Dataset overload takes the data set's Earth model: an estimate 1 m north of the truth
  // in the flat plane, 40 km from the origin, is exactly -1 m north there.
  Dataset d;
  d.info.earth = flat;
  d.truth = ft;
  Trajectory ftraj;
  EstimateEpoch fe;
  fe.t = SecondsToNs(2.0);
  fe.pos = plane.FromNed(p0 + vp * 2.0 + Vector3d(1.0, 0.0, 0.0));
  ftraj.epochs.push_back(fe);
  ftraj.dense.push_back(fe);
  EXPECT_TRUE(test::MatricesNear(ComputeErrors(ftraj, d).epochs[0].dp_n, Vector3d(-1, 0, 0), 1e-8));
  EXPECT_TRUE(
      test::MatricesNear(ComputeDenseErrors(ftraj, d).epochs[0].dp_n, Vector3d(-1, 0, 0), 1e-8));
  // The WGS-84 difference of the same points is rotated by ~40 km / R = 6 mrad: mm apart.
  const Vector3d wgs = ComputeErrors(ftraj, ft).epochs[0].dp_n;
  EXPECT_GT((wgs - Vector3d(-1, 0, 0)).norm(), 1e-4);
}

TEST(Metrics, EpochsOutsideTheTruthOrBadTruthAreErrors) {
  std::vector<TruthRecord> truth(3);
  for (int i = 0; i < 3; ++i) truth[i].t = SecondsToNs(i + 1.0);
  Trajectory traj;
  traj.epochs.resize(1);
  traj.epochs[0].t = SecondsToNs(0.5);
  EXPECT_THROW(ComputeErrors(traj, truth), std::invalid_argument);
  traj.epochs[0].t = SecondsToNs(3.0) + 1;
  EXPECT_THROW(ComputeErrors(traj, truth), std::invalid_argument);
  traj.epochs[0].t = SecondsToNs(3.0);
  EXPECT_NO_THROW(ComputeErrors(traj, truth));
  EXPECT_THROW(ComputeErrors(traj, std::vector<TruthRecord>{}), std::invalid_argument);
  truth[2].t = truth[1].t;
  EXPECT_THROW(ComputeErrors(traj, truth), std::invalid_argument);
  // The dense variant reads `dense`.
  truth[2].t = SecondsToNs(3.0);
  traj.dense.resize(2);
  traj.dense[0].t = SecondsToNs(1.5);
  traj.dense[1].t = SecondsToNs(2.5);
  EXPECT_EQ(ComputeDenseErrors(traj, truth).epochs.size(), 2u);
}

// Innovations y = S^1/2 w with w white or AR(1), S a fixed SPD matrix per kind.
std::vector<Innovation> MakeInnovations(std::uint64_t seed, int n, double ar, const Matrix3d& S,
                                        const std::string& kind) {
  BoxMuller rng(seed);
  const Matrix3d L = S.llt().matrixL();
  std::vector<Innovation> out;
  Vector3d x = rng.Normal3();
  for (int i = 0; i < n; ++i) {
    if (i > 0) x = ar * x + std::sqrt(1.0 - ar * ar) * rng.Normal3();  // unit variance
    Innovation in;
    in.t = SecondsToNs(i);
    in.kind = kind;
    in.S = S;
    in.y = L * x;
    in.nis = -1.0;  // must not be read
    out.push_back(in);
  }
  return out;
}

TEST(Metrics, WhitenessFlagsAnAr1SequenceAndPassesAWhiteOne) {
  test::Random r(3);
  const Matrix3d Sp = RandomSpd(&r, 4.0), Sv = RandomSpd(&r, 0.01);
  std::vector<Innovation> inn = MakeInnovations(21, 1000, 0.0, Sp, "gnss_position");
  const std::vector<Innovation> vel = MakeInnovations(22, 1000, 0.8, Sv, "gnss_velocity");
  inn.insert(inn.end(), vel.begin(), vel.end());
  const NisResult nis = ComputeNis(inn);

  ASSERT_EQ(nis.kinds.size(), 2u);
  const NisKindResult& p = *nis.Find("gnss_position");
  EXPECT_EQ(p.dof, 3);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_NEAR(p.mean_nis, 3.0, 4.0 * std::sqrt(6.0 / 1000));
  EXPECT_NEAR(p.frac_inside, 0.95, 0.03);
  EXPECT_NEAR(p.bounds.lo, 0.216, 0.0005);
  EXPECT_EQ(p.whiteness.max_lag, 10);
  EXPECT_NEAR(p.whiteness.band, 1.96 / std::sqrt(1000.0), 1e-4);
  EXPECT_GE(p.whiteness.frac_inside, 0.85);
  EXPECT_TRUE(p.whiteness.white);

  // AR(1) with 0.8: r(1) = 0.8, r(10) = 0.8^10 = 0.11 > band 0.062: every lag outside.
  const Whiteness& v = nis.Find("gnss_velocity")->whiteness;
  EXPECT_FALSE(v.white);
  EXPECT_LE(v.frac_inside, 0.3);  // white sequences give ~0.95
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v.acf[0](k), 0.8, 0.06);
  // Its NIS is still chi-square(3) in distribution (only correlated): mean near 3.
  EXPECT_NEAR(nis.Find("gnss_velocity")->mean_nis, 3.0, 0.5);
}

TEST(Metrics, RejectedInnovationsAreLeftOutByDefault) {
  std::vector<Innovation> inn = MakeInnovations(5, 200, 0.0, Matrix3d::Identity(), "gnss_position");
  for (int i = 0; i < 200; i += 20) {
    inn[i].y = Vector3d(100, 0, 0);
    inn[i].rejected = true;
  }
  const NisResult a = ComputeNis(inn);
  EXPECT_EQ(a.Find("gnss_position")->count, 190u);
  EXPECT_EQ(a.Find("gnss_position")->rejected, 10u);
  EXPECT_LT(a.Find("gnss_position")->mean_nis, 4.0);
  NisOptions o;
  o.include_rejected = true;
  const NisResult b = ComputeNis(inn, o);
  EXPECT_EQ(b.Find("gnss_position")->count, 200u);
  EXPECT_GT(b.Find("gnss_position")->mean_nis, 400.0);  // 10 of 200 with NIS 10^4
  EXPECT_EQ(a.Find("gnss_velocity"), nullptr);          // no such innovations: no result
  // A non-positive-definite S is an error.
  inn[1].S = -Matrix3d::Identity();
  EXPECT_THROW(ComputeNis(inn), std::invalid_argument);
}

TEST(Metrics, MonteCarloNisAveragedOverRuns) {
  std::vector<std::vector<Innovation>> runs;
  for (int k = 0; k < 50; ++k) {
    runs.push_back(MakeInnovations(300 + k, 400, 0.0, Matrix3d::Identity() * 2.0, "gnss_velocity"));
  }
  const MonteCarloNis mc = AggregateNis(runs);
  EXPECT_EQ(mc.runs, 50u);
  EXPECT_NEAR(mc.Find("gnss_velocity")->bounds.lo, 2.36, 0.005);
  EXPECT_NEAR(mc.Find("gnss_velocity")->bounds.hi, 3.72, 0.005);
  EXPECT_EQ(mc.Find("gnss_velocity")->n_finite, 400u);
  EXPECT_NEAR(mc.Find("gnss_velocity")->frac_inside, 0.95, 0.045);
  EXPECT_NEAR(mc.Find("gnss_velocity")->overall_mean, 3.0, 0.05);
  EXPECT_EQ(mc.Find("gnss_position"), nullptr);
  runs[7].pop_back();
  EXPECT_THROW(AggregateNis(runs), std::invalid_argument);
}

TEST(Metrics, NisOfKindsOfAnyDimensionUsesTheirOwnDegreesOfFreedom) {
  // A scalar kind (depth, 1 dof) and a 2-dof kind beside a 3-dof one, interleaved in time.
  BoxMuller rng(41);
  std::vector<Innovation> inn;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    Innovation d;
    d.t = SecondsToNs(i);
    d.kind = "depth";
    d.S = Eigen::MatrixXd::Constant(1, 1, 0.25);
    d.y = Eigen::VectorXd::Constant(1, 0.5 * rng.Normal());
    inn.push_back(d);
    Innovation h;
    h.t = SecondsToNs(i) + 1;
    h.kind = "speed_log";
    h.S = Eigen::Matrix2d(Eigen::Vector2d(0.01, 0.04).asDiagonal());
    h.y = Eigen::Vector2d(0.1 * rng.Normal(), 0.2 * rng.Normal());
    inn.push_back(h);
  }
  const NisResult r = ComputeNis(inn);
  ASSERT_EQ(r.kinds.size(), 2u);
  EXPECT_EQ(r.kinds[0].kind, "depth");
  EXPECT_EQ(r.kinds[0].dof, 1);
  EXPECT_EQ(r.kinds[1].dof, 2);
  // Mean NIS is the dof, within 4 standard errors sqrt(2 dof / n).
  EXPECT_NEAR(r.kinds[0].mean_nis, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(r.kinds[1].mean_nis, 2.0, 4.0 * std::sqrt(4.0 / n));
  // Bounds of one chi-square variable of that dof (95%): 1 dof [0.00098, 5.02], 2 dof [0.0506,
  // 7.38].
  EXPECT_NEAR(r.kinds[0].bounds.lo, 0.000982, 1e-5);
  EXPECT_NEAR(r.kinds[0].bounds.hi, 5.024, 1e-3);
  EXPECT_NEAR(r.kinds[1].bounds.hi, 7.378, 1e-3);
  EXPECT_NEAR(r.kinds[0].frac_inside, 0.95, 0.02);
  EXPECT_EQ(r.kinds[1].whiteness.dim, 2);
  EXPECT_EQ(r.kinds[1].whiteness.acf.front().size(), 2);
  EXPECT_TRUE(r.kinds[0].whiteness.white);
  const std::string report = FormatNisReport(r);
  EXPECT_NE(report.find("NIS depth"), std::string::npos) << report;
  EXPECT_NE(report.find("(2 expected)"), std::string::npos) << report;
  // An innovation of a kind with another size than the kind's first is an error.
  inn[3].y = Eigen::Vector3d::Zero();
  inn[3].S = Eigen::Matrix3d::Identity();
  EXPECT_THROW(ComputeNis(inn), std::invalid_argument);
}

TEST(Metrics, OutagesOnASyntheticFixList) {
  // Fixes at 1 s, with 1.4 s jitter (not an outage), a 1.6 s gap and a 10 s gap.
  std::vector<double> ts = {0, 1, 2, 3, 4.4, 5.4, 7.0, 8.0, 18.0, 19.0, 20.0};
  std::vector<TimeNs> fixes;
  for (double t : ts) fixes.push_back(SecondsToNs(t));
  std::vector<Outage> o = FindOutages(fixes, SecondsToNs(1.0));
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].start, SecondsToNs(5.4));
  EXPECT_EQ(o[0].end, SecondsToNs(7.0));
  EXPECT_NEAR(o[0].duration_s, 1.6, 1e-12);
  EXPECT_EQ(o[1].start, SecondsToNs(8.0));
  EXPECT_EQ(o[1].end, SecondsToNs(18.0));
  EXPECT_TRUE(std::isnan(o[1].max_horizontal));
  // Exactly 1.5 intervals is not an outage (strictly longer is).
  EXPECT_TRUE(FindOutages({0, SecondsToNs(1.5)}, SecondsToNs(1.0)).empty());
  EXPECT_THROW(FindOutages({0, 0}, SecondsToNs(1.0)), std::invalid_argument);
  EXPECT_THROW(FindOutages({0, 1}, 0), std::invalid_argument);

  // Dense errors every 0.25 s: horizontal error grows during the second gap like the time since
  // 8 s (m), peaking at 9 m at 17 s and then shrinking to 2 m at 18 s; elsewhere 0.1 m.
  ErrorSeries e;
  for (int i = 0; i <= 80; ++i) {
    EpochError x;
    x.t = SecondsToNs(0.25 * i);
    const double t = 0.25 * i;
    if (t > 8.0 && t <= 17.0) {
      x.horizontal = t - 8.0;
    } else if (t > 17.0 && t <= 18.0) {
      x.horizontal = 9.0 - 7.0 * (t - 17.0);
    } else {
      x.horizontal = 0.1;
    }
    e.epochs.push_back(x);
  }
  ScoreOutages(e, &o);
  EXPECT_EQ(o[1].epochs, 39u);  // (8, 18) at 0.25 s
  EXPECT_DOUBLE_EQ(o[1].max_horizontal, 9.0);
  EXPECT_EQ(o[1].t_max, SecondsToNs(17.0));
  EXPECT_DOUBLE_EQ(o[1].end_horizontal, 9.0 - 7.0 * 0.75);  // at 17.75 s, before the fix at 18 s
  EXPECT_EQ(o[1].t_end_epoch, SecondsToNs(17.75));
  EXPECT_EQ(o[0].epochs, 6u);  // 5.5, 5.75, ..., 6.75
  EXPECT_EQ(o[0].t_end_epoch, SecondsToNs(6.75));
  EXPECT_DOUBLE_EQ(o[0].max_horizontal, 0.1);

  // The end epoch is the last before the fix: with output only every 3 s, 15 s for the
  // second gap.
  ErrorSeries sparse;
  for (int i = 0; i <= 6; ++i) {  // 0, 3, ..., 15, then 19
    EpochError x;
    x.t = SecondsToNs(i < 6 ? 3.0 * i : 19.0);
    x.horizontal = i;
    sparse.epochs.push_back(x);
  }
  ScoreOutages(sparse, &o);
  EXPECT_EQ(o[1].t_end_epoch, SecondsToNs(15.0));
  EXPECT_DOUBLE_EQ(o[1].end_horizontal, 5.0);
  EXPECT_EQ(o[1].epochs, 3u);  // 9, 12, 15
  EXPECT_EQ(o[0].epochs, 1u);  // 6
}

TEST(Metrics, SummaryTableAndErrorCsv) {
  Summary a;
  a.estimator = "ekf";
  a.horizontal = {10, 1.23456, 4.5, 3.25};
  a.norm3d = {10, 2.0, 5.0, 4.0};
  a.vel3d = {10, 0.05, 0.1, 0.09};
  a.roll = {10, 1.0 * kDeg, 2 * kDeg, 1.5 * kDeg};
  a.pitch = {10, 0.5 * kDeg, 1 * kDeg, 0.9 * kDeg};
  a.yaw = {10, 2.0 * kDeg, 4 * kDeg, 3 * kDeg};
  a.mean_nees_pos = 3.1;
  a.mean_nees_vel = 2.9;
  a.mean_nees_att = 3.05;
  Summary b;
  b.estimator = "gnss_only_long_name";
  b.horizontal = {5, 3.0, 6.0, 5.5};
  b.norm3d = {5, 4.0, 7.0, 6.0};
  b.mean_nees_pos = 1.0;
  b.mean_nees_vel = b.mean_nees_att = std::nan("");
  const std::string table = FormatSummaryTable({a, b});
  std::istringstream in(table);
  std::string header, rule, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, rule);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header.rfind("estimator", 0), 0u);
  EXPECT_NE(header.find("h_rms_m"), std::string::npos);
  EXPECT_NE(header.find("nees_att"), std::string::npos);
  EXPECT_EQ(row1.rfind("ekf ", 0), 0u);
  EXPECT_NE(row1.find("1.235"), std::string::npos);  // h RMS, 3 decimals
  EXPECT_NE(row1.find("2.000"), std::string::npos);  // yaw RMS in deg
  EXPECT_NE(row1.find("3.05"), std::string::npos);   // NEES att
  EXPECT_EQ(row2.rfind("gnss_only_long_name", 0), 0u);
  EXPECT_EQ(row2.back(), '-');            // missing NEES
  EXPECT_EQ(header.size(), row1.size());  // aligned columns
  EXPECT_EQ(row1.size(), row2.size());

  // CSV: header with units, one row per epoch, NaN as "nan", Euler errors in degrees.
  ErrorSeries s;
  EpochError x;
  x.t = SecondsToNs(1.5);
  x.dp_n = Vector3d(1, 2, 3);
  x.yaw = 0.5 * kDeg;
  x.nees_vel = std::nan("");
  s.epochs = {x, x};
  const std::string path = ::testing::TempDir() + "/metrics_errors.csv";
  WriteErrorCsv(s, path);
  std::ifstream f(path);
  std::string h, l1, l2, l3;
  std::getline(f, h);
  std::getline(f, l1);
  std::getline(f, l2);
  EXPECT_FALSE(std::getline(f, l3));
  EXPECT_EQ(h.rfind("t_s,interpolated,dp_n_m,dp_e_m,dp_d_m,dp_h_m,dp_3d_m,dv_n_m_s", 0), 0u);
  EXPECT_NE(h.find("yaw_err_deg"), std::string::npos);
  EXPECT_EQ(l1.rfind("1.500000000,0,1,2,3,", 0), 0u);
  EXPECT_NE(l1.find(",nan,"), std::string::npos);
  std::vector<std::string> names, fields;
  for (std::istringstream hs(h); std::getline(hs, extra, ',');) names.push_back(extra);
  for (std::istringstream ls(l1); std::getline(ls, extra, ',');) fields.push_back(extra);
  ASSERT_EQ(names.size(), fields.size());
  const auto yaw_col = std::find(names.begin(), names.end(), "yaw_err_deg") - names.begin();
  EXPECT_NEAR(std::stod(fields[yaw_col]), 0.5, 1e-12);
  EXPECT_EQ(std::count(l1.begin(), l1.end(), ','), std::count(h.begin(), h.end(), ','));
}

}  // namespace
}  // namespace seanav::eval
