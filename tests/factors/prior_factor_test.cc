// PriorFactor: GradientChecker with our manifold, zero at the prior, whitening.
#include "seanav/factors/prior_factor.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>

#include "factor_test_util.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {
namespace {

using test_util::StateBlocks;

Matrix15d RandomCovariance(test::Random* rng) {
  Eigen::Matrix<double, 15, 15> A;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) = rng->Uniform(-1, 1);
  return A * A.transpose() + 0.1 * Matrix15d::Identity();
}

TEST(PriorFactor, GradientChecker) {
  test::Random rng(21);
  RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds = {nullptr, &qm, nullptr, nullptr, nullptr};
  for (int trial = 0; trial < 10; ++trial) {
    const ImuState prior = test_util::RandomState(&rng);
    std::unique_ptr<PriorFactor> f(PriorFactor::Create(prior, RandomCovariance(&rng)));
    ImuState x = prior;
    x.p_w += rng.UniformVec3(-3, 3);
    x.q_wb = x.q_wb * so3::ExpQuat(Eigen::Vector3d(rng.Uniform(0, 2.0) * rng.UnitVec3()));
    x.v_w += rng.UniformVec3(-1, 1);
    x.bias.gyro += rng.UniformVec3(-0.01, 0.01);
    StateBlocks b(x);
    std::vector<double*> p = b.Pointers();
    ceres::GradientChecker checker(f.get(), &manifolds, ceres::NumericDiffOptions{});
    EXPECT_TRUE(test_util::ProbeOk(checker, p.data(), 1e-6));
  }
}

TEST(PriorFactor, ResidualIsWhitenedTangentDifference) {
  test::Random rng(22);
  const ImuState prior = test_util::RandomState(&rng);
  const Matrix15d C = RandomCovariance(&rng);
  std::unique_ptr<PriorFactor> f(PriorFactor::Create(prior, C));
  StateBlocks b0(prior);
  std::vector<double*> p0 = b0.Pointers();
  Vector15d r;
  ASSERT_TRUE(f->Evaluate(p0.data(), r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-12);
  // A body-side rotation of 0.01 rad about x shows up as S [0 0 0 0.01 0 0 ...].
  ImuState x = prior;
  x.q_wb = x.q_wb * so3::ExpQuat(Eigen::Vector3d(0.01, 0, 0));
  StateBlocks b(x);
  std::vector<double*> p = b.Pointers();
  ASSERT_TRUE(f->Evaluate(p.data(), r.data(), nullptr));
  Vector15d e = Vector15d::Zero();
  e(3) = 0.01;
  EXPECT_TRUE(test::MatricesNear(r, f->sqrt_information() * e, 1e-12));
  // Cost 1/2 e^T C^-1 e.
  EXPECT_NEAR(r.squaredNorm(), e.dot(C.inverse() * e), 1e-10 * r.squaredNorm());
}

TEST(PriorFactor, RejectsBadCovariance) {
  test::Random rng(23);
  EXPECT_THROW(PriorFactor::Create(test_util::RandomState(&rng), -Matrix15d::Identity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
