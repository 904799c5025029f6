// The truth generator against independent references: GeographicLib's rhumb lines and
// geodesics (WGS-84), closed-form circles in flat Earth, the exact static IMU readings, finite
// differences for the antenna velocity.
#include "seanav/sim/truth.h"

#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/Rhumb.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav/sim/simulate.h"
#include "seanav_test/numerical.h"

namespace seanav::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Segment Cruise(double T) {
  Segment s;
  s.type = Segment::Type::kCruise;
  s.duration = T;
  return s;
}

EarthModelOptions Wgs84() { return {}; }
EarthModelOptions Flat() {
  EarthModelOptions o;
  o.flat_earth = true;
  o.origin = {60 * kDeg, 5 * kDeg, 0.0};
  return o;
}

TEST(Truth, CruiseIsTheRhumbLineOfGeographicLib) {
  // 8 m/s at heading 30 deg for 1 h from 59.5 N: a rhumb line of 28.8 km.
  const double u = 8.0, psi = 30.0;
  const Truth truth(Voyage(u, psi * kDeg, {Cruise(3600)}), Wgs84(), {59.5 * kDeg, 10.6 * kDeg, 0.0},
                    0);
  const GeographicLib::Rhumb& rhumb = GeographicLib::Rhumb::WGS84();
  double worst = 0.0;
  for (double t : {1.0, 60.0, 600.0, 1234.5, 3600.0}) {
    double lat2, lon2;
    rhumb.Direct(59.5, 10.6, psi, u * t, lat2, lon2);
    const TruthState x = truth.At(SecondsToNs(t));
    const Eigen::Vector3d d =
        earth::NedDifference({x.pos_llh_or_ned(0), x.pos_llh_or_ned(1), x.pos_llh_or_ned(2)},
                             {lat2 * kDeg, lon2 * kDeg, 0.0});
    worst = std::max(worst, d.norm());
  }
  std::printf("[figure] truth vs GeographicLib rhumb line, 28.8 km: %.2e m\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(Truth, DueNorthCoversTheMeridianArcOfGeographicLib) {
  const Truth truth(Voyage(10.0, 0.0, {Cruise(1800)}), Wgs84(), {-20 * kDeg, 30 * kDeg, 0.0}, 0);
  const TruthState x = truth.At(SecondsToNs(1800.0));
  double s12;
  GeographicLib::Geodesic::WGS84().Inverse(-20.0, 30.0, x.pos_llh_or_ned(0) / kDeg,
                                           x.pos_llh_or_ned(1) / kDeg, s12);
  EXPECT_NEAR(s12, 18000.0, 1e-6);
  EXPECT_NEAR(x.pos_llh_or_ned(1), 30 * kDeg, 1e-15);
}

TEST(Truth, FlatEarthTurnIsACircleWithTheClosedFormReadings) {
  // Constant speed 5 m/s, a 360 deg turn at 3 deg/s with 5 s ramps: on the plateau the path is
  // a circle of radius u / r, the accelerometer reads the centripetal acceleration to starboard
  // and -g down, the gyro reads r about z. The circle's centre is fixed.
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_angle = 360 * kDeg;
  turn.turn_rate = 3 * kDeg;
  const double u = 5.0, r = 3 * kDeg, R = u / r;
  const Truth truth(Voyage(u, 0.0, {Cruise(10), turn, Cruise(10)}), Flat(), Eigen::Vector3d::Zero(),
                    0);
  const double g = EarthModel(Flat()).Gravity(Eigen::Vector3d::Zero())(2);
  Eigen::Vector2d centre0 = Eigen::Vector2d::Zero();
  for (double t = 20.0; t <= 120.0; t += 10.0) {
    const TruthState x = truth.At(SecondsToNs(t));
    const double psi = std::atan2(x.v_n(1), x.v_n(0));
    // Centre: to starboard of the velocity at distance R.
    const Eigen::Vector2d centre =
        x.pos_llh_or_ned.head<2>() + R * Eigen::Vector2d(-std::sin(psi), std::cos(psi));
    if (t == 20.0) centre0 = centre;
    EXPECT_LT((centre - centre0).norm(), 1e-8) << t;
    const ImuSample m = truth.MeanImu(SecondsToNs(t) - 10'000'000, SecondsToNs(t));
    EXPECT_TRUE(test::MatricesNear(m.f_b, Eigen::Vector3d(0.0, u * r, -g), 1e-12));
    EXPECT_TRUE(test::MatricesNear(m.w_b, Eigen::Vector3d(0.0, 0.0, r), 1e-15));
  }
}

TEST(Truth, StationaryReadingsAreEarthRateAndTheReactionToGravity) {
  const earth::Geodetic p{45 * kDeg, 7 * kDeg, 100.0};
  const Truth truth(Voyage(0.0, 90 * kDeg, {Cruise(100)}), Wgs84(), {p.lat, p.lon, p.h}, 0);
  const ImuSample m = truth.MeanImu(SecondsToNs(50.0), SecondsToNs(50.01));
  const Eigen::Matrix3d C_bn = so3::Exp(Eigen::Vector3d(0, 0, 90 * kDeg)).transpose();
  EXPECT_TRUE(test::MatricesNear(m.w_b, C_bn * earth::EarthRateNed(p.lat), 1e-18));
  EXPECT_TRUE(test::MatricesNear(m.f_b, -C_bn * earth::NormalGravityNed(p.lat, p.h), 1e-14));
}

TEST(Truth, AntennaVelocityIsTheDerivativeOfItsPosition) {
  Segment turn;
  turn.type = Segment::Type::kTurn;
  turn.turn_angle = 90 * kDeg;
  turn.turn_rate = 4 * kDeg;
  const Eigen::Vector3d lever(2.0, -1.0, -6.0);
  for (const EarthModelOptions& eo : {Wgs84(), Flat()}) {
    const EarthModel earth(eo);
    const Truth truth(Voyage(6.0, 0.0, {Cruise(5), turn}), eo,
                      earth.FromGeodetic({60 * kDeg, 5 * kDeg, 0.0}), 0);
    for (double t : {3.0, 12.0, 17.0, 25.0}) {
      // Fourth-order central difference with h = 0.05 s: truncation ~ h^4/30 |v^(5)| < 1e-10 m/s;
      // round-off ~ (1.4e-9 m, the resolution of a latitude in rad) / h = 3e-8 m/s. The frame
      // correction to the antenna's n is 2e-6 m/s here, so the test sees it.
      const double h = 0.05;
      const TruthState x = truth.At(SecondsToNs(t));
      const Eigen::Vector3d p0 = truth.AntennaPosition(x, lever);
      auto at = [&](double dt) {
        return earth.Difference(truth.AntennaPosition(truth.AtSeconds(t + dt), lever), p0);
      };
      const Eigen::Vector3d fd = (8.0 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12.0 * h);
      EXPECT_TRUE(test::MatricesNear(truth.AntennaVelocity(x, lever), fd, 1e-7)) << t;
    }
  }
}

TEST(Truth, ValueDependsOnlyOnTheTime) {
  const Truth a(Voyage(3.0, 0.3, {Cruise(500)}), Wgs84(), {0.5, 0.2, 0.0}, 0);
  const Truth b(Voyage(3.0, 0.3, {Cruise(500)}), Wgs84(), {0.5, 0.2, 0.0}, 0);
  (void)b.At(SecondsToNs(400.0));  // b's cursor ahead, then back
  (void)b.At(SecondsToNs(3.3));
  for (double t : {123.456, 0.001, 499.99}) {
    EXPECT_EQ(a.At(SecondsToNs(t)).pos_llh_or_ned, b.At(SecondsToNs(t)).pos_llh_or_ned);
  }
}

}  // namespace
// MeanImu's fast path (a 2-point Gauss-Legendre rule, wave phases rotated from an anchor, the
// IMU's offsets from the track added to first order) against a slow one: 5-point rules on four
// sub-intervals of each piece between the voyage's kinks, through AtSeconds (exact positions,
// every phase evaluated). On coastal: sea state 4, the IMU 5.4 m from the rotation centre,
// WGS-84, turns at up to 2 deg/s; every interval that holds a kink, and one every 1.37 s.
TEST(Truth, MeanImuMatchesAFinerQuadrature) {
  const Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/coastal.yaml");
  const Truth fast = MakeTruth(sc), slow = MakeTruth(sc);
  const TimeNs dt = 10'000'000, t0 = fast.t0();
  std::vector<long> rows;
  for (long k = 1; k * dt < fast.t_end() - t0; k += 137) rows.push_back(k);
  const std::vector<double>& kinks = fast.voyage().boundaries();
  for (double b : kinks) {
    const long k = static_cast<long>(std::ceil(b * 100.0));
    if (k >= 1 && k * dt <= fast.t_end() - t0) rows.push_back(k);
  }
  std::sort(rows.begin(), rows.end());
  static constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                   0.5384693101056831, 0.9061798459386640};
  static constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  double max_w = 0.0, max_f = 0.0;
  for (long k : rows) {
    const double a = NsToSeconds((k - 1) * dt), b = NsToSeconds(k * dt);
    std::vector<double> cuts{a};
    for (double s : kinks)
      if (s > a && s < b) cuts.push_back(s);
    cuts.push_back(b);
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
      for (int q = 0; q < 4; ++q) {
        const double lo = cuts[i] + (cuts[i + 1] - cuts[i]) * q / 4.0;
        const double half = (cuts[i + 1] - cuts[i]) / 8.0;
        for (int j = 0; j < 5; ++j) {
          const TruthState x = slow.AtSeconds(lo + half * (1.0 + kX[j]));
          w += kW[j] * half * x.w_ib_b;
          f += kW[j] * half * x.f_b;
        }
      }
    w /= (b - a);
    f /= (b - a);
    const ImuSample m = fast.MeanImu(t0 + (k - 1) * dt, t0 + k * dt);
    max_w = std::max(max_w, (m.w_b - w).cwiseAbs().maxCoeff());
    max_f = std::max(max_f, (m.f_b - f).cwiseAbs().maxCoeff());
  }
  std::printf(
      "[figure] coastal MeanImu vs 4x5-point quadrature over %zu rows: %.2e rad/s, "
      "%.2e m/s^2\n",
      rows.size(), max_w, max_f);
  EXPECT_LT(max_w, 2e-10);
  EXPECT_LT(max_f, 1e-8);
}

}  // namespace seanav::sim
