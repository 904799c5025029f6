// The Earth model against an independent library, GeographicLib (Karney), and against
// kinematic definitions where GeographicLib has no counterpart (Earth and transport rates).
#include "seanav/core/earth.h"

#include <gtest/gtest.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav::earth {
namespace {

using Eigen::Vector3d;
using test::MatricesNear;

constexpr double kDeg = kDegToRad;

// GeographicLib's normal gravity in NED (it returns north and up components).
Vector3d GeographicLibGravityNed(double lat_deg, double h) {
  double gy = 0, gz = 0;
  GeographicLib::NormalGravity::WGS84().Gravity(lat_deg, h, gy, gz);
  return Vector3d(gy, 0.0, -gz);
}

TEST(Earth, GravityAt45DegAnd1000mMatchesGeographicLib) {
  const Vector3d ours = NormalGravityNed(45.0 * kDeg, 1000.0);
  const Vector3d ref = GeographicLibGravityNed(45.0, 1000.0);
  EXPECT_LT((ours - ref).norm() / ref.norm(), 1e-9) << ours.transpose() << "\n" << ref.transpose();
  EXPECT_LT(ours(0), -8e-6);  // the small northward deflection at height is there and has its sign
}

TEST(Earth, GravityEverywhereMatchesGeographicLib) {
  test::Random rng(11);
  for (int i = 0; i < 2000; ++i) {
    const double lat = rng.Uniform(-90, 90), h = rng.Uniform(-500, 12000);
    const Vector3d ours = NormalGravityNed(lat * kDeg, h);
    const Vector3d ref = GeographicLibGravityNed(lat, h);
    ASSERT_LT((ours - ref).norm() / ref.norm(), 1e-12) << "lat " << lat << " h " << h;
  }
  for (double lat : {-90.0, 0.0, 90.0}) {
    EXPECT_LT((NormalGravityNed(lat * kDeg, 0.0) - GeographicLibGravityNed(lat, 0.0)).norm(),
              1e-11);
  }
}

TEST(Earth, SomiglianaIsExactOnTheSurfaceAndItsSeriesIsClose) {
  test::Random rng(12);
  for (int i = 0; i < 500; ++i) {
    const double lat = rng.Uniform(-90, 90);
    const double ref = GeographicLib::NormalGravity::WGS84().SurfaceGravity(lat);
    EXPECT_NEAR(SomiglianaGravity(lat * kDeg), ref, 1e-11 * ref);
    // The second-order series in h: within its documented accuracy (1.1e-8 relative at 1 km).
    const Vector3d exact = GeographicLibGravityNed(lat, 1000.0);
    EXPECT_NEAR(SomiglianaGravityWithHeight(lat * kDeg, 1000.0), exact.norm(),
                1.1e-8 * exact.norm());
  }
}

TEST(Earth, RadiiMatchGeographicLib) {
  const auto& ell = GeographicLib::Ellipsoid::WGS84();
  for (double lat : {0.0, 45.0, -45.0, 60.0, 89.999, 90.0}) {
    const auto r = Radii(lat * kDeg);
    EXPECT_NEAR(r.meridian, ell.MeridionalCurvatureRadius(lat), 1e-9 * r.meridian);
    EXPECT_NEAR(r.prime_vertical, ell.TransverseCurvatureRadius(lat), 1e-9 * r.prime_vertical);
  }
}

TEST(Earth, GeodeticToEcefAndBackMatchGeographicLib) {
  const auto& gc = GeographicLib::Geocentric::WGS84();
  test::Random rng(13);
  int n_polar = 0;
  for (int i = 0; i < 20000; ++i) {
    // A quarter of the points within 0.01 deg of a pole; heights from -100 m to 10 km.
    double lat = rng.Uniform(-90, 90);
    if (i % 4 == 0) {
      lat = (i % 8 == 0 ? 1 : -1) * (90.0 - rng.Uniform(0.0, 0.01));
      ++n_polar;
    }
    const double lon = rng.Uniform(-180, 180), h = rng.Uniform(-100, 10000);
    double X, Y, Z;
    gc.Forward(lat, lon, h, X, Y, Z);
    const Vector3d ref(X, Y, Z);
    const Geodetic g{lat * kDeg, lon * kDeg, h};
    const Vector3d ours = GeodeticToEcef(g);
    ASSERT_LT((ours - ref).norm(), 1e-8) << lat << " " << lon << " " << h;
    // Reverse: compare in metres (latitude error times the radius, etc.).
    double lat_r, lon_r, h_r;
    gc.Reverse(X, Y, Z, lat_r, lon_r, h_r);
    const Geodetic back = EcefToGeodetic(ref);
    const double R = wgs84::kA + h;
    ASSERT_LT(std::abs(back.lat - lat_r * kDeg) * R, 1e-8) << lat << " " << lon << " " << h;
    ASSERT_LT(std::abs(so3::WrapAngle(back.lon - lon_r * kDeg)) * R * std::cos(back.lat), 1e-8);
    ASSERT_LT(std::abs(back.h - h_r), 1e-8);
    // Round trip geodetic -> ECEF -> geodetic -> ECEF, in metres.
    ASSERT_LT((GeodeticToEcef(EcefToGeodetic(ours)) - ours).norm(), 1e-8);
  }
  EXPECT_GT(n_polar, 4000);
  // Exactly at the poles and on the equator.
  for (double lat : {-90.0, 0.0, 90.0}) {
    const Geodetic g{lat * kDeg, 0.3, 1234.5};
    const Geodetic back = EcefToGeodetic(GeodeticToEcef(g));
    EXPECT_NEAR(back.lat, g.lat, 1e-15);
    EXPECT_NEAR(back.h, g.h, 1e-8);
  }
}

TEST(Earth, LocalNedMatchesGeographicLibLocalCartesianAndRoundTrips) {
  test::Random rng(14);
  for (int k = 0; k < 20; ++k) {
    const Geodetic origin{rng.Uniform(-89.9, 89.9) * kDeg, rng.Uniform(-180, 180) * kDeg,
                          rng.Uniform(-50, 500)};
    const LocalNed ned(origin);
    GeographicLib::LocalCartesian lc(origin.lat / kDeg, origin.lon / kDeg, origin.h);
    for (int i = 0; i < 200; ++i) {
      // Points up to 50 km away and 10 km up.
      const Vector3d p_n = rng.UniformVec3(-50000, 50000).cwiseProduct(Vector3d(1, 1, 0.2));
      const Geodetic g = ned.FromNed(p_n);
      double x, y, z;  // GeographicLib's local frame is east-north-up
      lc.Forward(g.lat / kDeg, g.lon / kDeg, g.h, x, y, z);
      ASSERT_LT((Vector3d(y, x, -z) - p_n).norm(), 1e-8);
      ASSERT_LT((ned.ToNed(g) - p_n).norm(), 1e-8);
    }
  }
}

TEST(Earth, NedDifferenceIsTheEcefDifferenceInTheLocalFrame) {
  const Geodetic b{0.7, -1.2, 30.0};
  const auto r = Radii(b.lat);
  // 1e-6 rad north and east: metres to first order (R_N + h) dlat and (R_E + h) cos(lat) dlon.
  const Geodetic a{b.lat + 1e-6, b.lon + 1e-6, b.h + 2.0};
  const Vector3d d = NedDifference(a, b);
  EXPECT_NEAR(d(0), (r.meridian + b.h) * 1e-6, 1e-4);
  EXPECT_NEAR(d(1), (r.prime_vertical + b.h) * std::cos(b.lat) * 1e-6, 1e-4);
  EXPECT_NEAR(d(2), -2.0, 1e-4);
}

TEST(Earth, EarthRateIsTheEcefSpinVectorInNed) {
  for (double lat : {-80.0, -30.0, 0.0, 45.0, 89.0}) {
    const auto C_en = RotationEcefFromNed(lat * kDeg, 0.4);
    const Vector3d ref = C_en.transpose() * Vector3d(0, 0, wgs84::kOmegaIe);
    EXPECT_TRUE(MatricesNear(EarthRateNed(lat * kDeg), ref, 1e-20));
    // C_en is a rotation whose down column points to -(ellipsoid normal).
    EXPECT_TRUE(MatricesNear(C_en.transpose() * C_en, Eigen::Matrix3d::Identity(), 1e-15));
    EXPECT_NEAR(C_en.determinant(), 1.0, 1e-15);
  }
}

// Transport rate from its definition: the rate at which the NED frame turns relative to ECEF as
// the point moves, [w_en^n]x = C_ne dC_en/dt. The motion is a straight ECEF line with the given
// NED velocity, and geodetic coordinates along it come from GeographicLib, so nothing of ours
// but the function under test is used.
TEST(Earth, TransportRateMatchesTheTurningOfTheNedFrame) {
  const auto& gc = GeographicLib::Geocentric::WGS84();
  test::Random rng(15);
  for (int i = 0; i < 50; ++i) {
    const double lat0 = rng.Uniform(-80, 80), lon0 = rng.Uniform(-180, 180),
                 h0 = rng.Uniform(0, 3000);
    const Vector3d v_n = rng.UniformVec3(-300, 300);
    double X, Y, Z;
    gc.Forward(lat0, lon0, h0, X, Y, Z);
    const Eigen::Matrix3d C0 = RotationEcefFromNed(lat0 * kDeg, lon0 * kDeg);
    const Vector3d v_e = C0 * v_n;
    auto C_at = [&](double t) {
      double la, lo, hh;
      gc.Reverse(X + v_e.x() * t, Y + v_e.y() * t, Z + v_e.z() * t, la, lo, hh);
      return RotationEcefFromNed(la * kDeg, lo * kDeg);
    };
    const double dt = 1e-3;
    const Eigen::Matrix3d dC = (C_at(dt) - C_at(-dt)) / (2 * dt);
    const Vector3d w_ref = so3::Vee(C0.transpose() * dC);
    const Vector3d w = TransportRateNed(lat0 * kDeg, h0, v_n);
    EXPECT_LT((w - w_ref).norm(), 1e-10 + 1e-6 * w.norm()) << w.transpose() << "\n"
                                                           << w_ref.transpose();
  }
}

}  // namespace
}  // namespace seanav::earth
