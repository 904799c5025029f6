// Our attitude manifold: Ceres' manifold invariants, and that it is the right-perturbed,
// full-angle tangent the conventions fix (not Ceres' left, half-angle one).
#include "seanav/factors/so3_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace ceres {  // the invariant matcher must be used inside namespace ceres
namespace {

TEST(RightQuaternionManifold, InvariantsHold) {
  seanav::test::Random rng(31);
  seanav::factors::RightQuaternionManifold m;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond q = seanav::so3::ExpQuat(rng.Uniform(0, 3.1) * rng.UnitVec3());
    const Eigen::Vector4d x = q.coeffs();
    const Eigen::Vector4d y = seanav::so3::ExpQuat(rng.Uniform(0, 3.1) * rng.UnitVec3()).coeffs();
    const Eigen::Vector3d delta = rng.Uniform(0, 1.0) * rng.UnitVec3();
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, x, delta, y, 1e-10);
  }
}

}  // namespace
}  // namespace ceres

namespace seanav::factors {
namespace {

TEST(RightQuaternionManifold, PlusIsRightMultiplicationByTheFullAngle) {
  RightQuaternionManifold m;
  const Eigen::Quaterniond q = so3::ExpQuat(Eigen::Vector3d(0.4, -1.0, 0.2));
  const Eigen::Vector3d d(0.0, 0.0, 0.1);  // 0.1 rad about body z
  Eigen::Quaterniond out;
  ASSERT_TRUE(m.Plus(q.coeffs().data(), d.data(), out.coeffs().data()));
  const Eigen::Matrix3d expected =
      q.toRotationMatrix() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(test::MatricesNear(out.toRotationMatrix(), expected, 1e-15));
  // And Minus recovers it.
  Eigen::Vector3d back;
  ASSERT_TRUE(m.Minus(out.coeffs().data(), q.coeffs().data(), back.data()));
  EXPECT_TRUE(test::MatricesNear(back, d, 1e-15));
}

}  // namespace
}  // namespace seanav::factors
