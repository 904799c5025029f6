// EarthModel: the same position algebra in both modes, and the linearized gravity's error bound.
#include "seanav/core/earth_model.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using Eigen::Vector3d;
using test::MatricesNear;

EarthModel Model(bool flat) {
  EarthModelOptions o;
  o.flat_earth = flat;
  o.origin = earth::Geodetic{0.6, -0.3, 15.0};
  return EarthModel(o);
}

TEST(EarthModel, DisplaceAndDifferenceAreInversesInBothModes) {
  test::Random rng(41);
  for (bool flat : {false, true}) {
    const EarthModel em = Model(flat);
    for (int i = 0; i < 200; ++i) {
      const earth::Geodetic g{0.6 + rng.Uniform(-0.01, 0.01), -0.3 + rng.Uniform(-0.01, 0.01),
                              rng.Uniform(-10, 100)};
      const Vector3d pos = em.FromGeodetic(g);
      const Vector3d dp = rng.UniformVec3(-5000, 5000);
      const Vector3d moved = em.Displace(pos, dp);
      ASSERT_TRUE(MatricesNear(em.Difference(moved, pos), dp, 1e-8)) << "flat " << flat;
      const earth::Geodetic back = em.ToGeodetic(pos);
      ASSERT_LT(earth::NedDifference(back, g).norm(), 1e-8);
    }
  }
}

TEST(EarthModel, FlatModeHasConstantGravityAndNoRotation) {
  const EarthModel em = Model(true);
  const Vector3d g0 = em.Gravity(Vector3d::Zero());
  EXPECT_NEAR(g0(2), earth::NormalGravityNed(0.6, 15.0).norm(), 1e-12);
  EXPECT_TRUE(MatricesNear(em.Gravity(Vector3d(1000, 2000, -50)), g0, 0.0));
  EXPECT_TRUE(MatricesNear(em.EarthRate(Vector3d(1, 2, 3)), Vector3d::Zero(), 0.0));
  EXPECT_TRUE(
      MatricesNear(em.TransportRate(Vector3d(1, 2, 3), Vector3d(10, 0, 0)), Vector3d::Zero(), 0.0));
  EarthModelOptions o;
  o.flat_earth = true;
  o.flat_gravity = -1.0;
  EXPECT_FALSE(o.Validate().empty());
  EXPECT_THROW(EarthModel{o}, std::invalid_argument);
}

TEST(EarthModel, LinearizedGravityStaysWithinItsBound) {
  LinearizedGravity lg;
  test::Random rng(42);
  double lat = 0.7, h = 0.0, worst = 0.0;
  for (int i = 0; i < 200000; ++i) {  // a random walk of ~1 m steps over tens of km
    lat += rng.Uniform(-1, 1.2) / 6.4e6;
    h += rng.Uniform(-0.2, 0.2);
    worst = std::max(worst, (lg.At(lat, h) - earth::NormalGravityNed(lat, h)).norm());
  }
  std::printf("[figure] linearized gravity: worst error %.2e m/s^2 over a random walk\n", worst);
  EXPECT_LT(worst, 3e-9);
}

}  // namespace
}  // namespace seanav
