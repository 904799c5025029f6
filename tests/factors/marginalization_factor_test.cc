// MarginalizationFactor: r0 at the linearization point, first-order behaviour, GradientChecker
// with our quaternion manifold, a Euclidean block and a Ceres manifold (numeric fallback).
#include "seanav/factors/marginalization_factor.h"

#include <memory>

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "seanav/core/so3.h"
#include "seanav/factors/so3_manifold.h"
#include "seanav_test/numerical.h"

namespace seanav::factors {
namespace {

struct Prior {
  RightQuaternionManifold qm;
  ceres::EigenQuaternionManifold eq;  // a manifold we do not special-case
  Eigen::Vector4d q_lin, q2_lin;
  Eigen::Vector3d p_lin;
  Eigen::VectorXd r0;
  Eigen::MatrixXd J;
  std::unique_ptr<MarginalizationFactor> f;
  explicit Prior(test::Random* rng) {
    q_lin = so3::ExpQuat(Eigen::Vector3d(rng->Uniform(0, 2.5) * rng->UnitVec3())).coeffs();
    q2_lin = so3::ExpQuat(Eigen::Vector3d(rng->Uniform(0, 2.5) * rng->UnitVec3())).coeffs();
    p_lin = rng->UniformVec3(-100, 100);
    r0 = Eigen::VectorXd::NullaryExpr(7, [&]() { return rng->Uniform(-1, 1); });
    J = Eigen::MatrixXd::NullaryExpr(7, 9, [&]() { return rng->Uniform(-2, 2); });
    std::vector<MarginalizationFactor::Block> blocks(3);
    blocks[0].x_lin.assign(q_lin.data(), q_lin.data() + 4);
    blocks[0].manifold = &qm;
    blocks[1].x_lin.assign(p_lin.data(), p_lin.data() + 3);
    blocks[2].x_lin.assign(q2_lin.data(), q2_lin.data() + 4);
    blocks[2].manifold = &eq;
    f.reset(MarginalizationFactor::Create(blocks, r0, J));
  }
};

TEST(MarginalizationFactor, ResidualIsR0PlusJTimesMinus) {
  test::Random rng(41);
  Prior s(&rng);
  Eigen::Vector4d q = s.q_lin, q2 = s.q2_lin;
  Eigen::Vector3d p = s.p_lin;
  const double* params[3] = {q.data(), p.data(), q2.data()};
  Eigen::VectorXd r(7);
  ASSERT_TRUE(s.f->Evaluate(params, r.data(), nullptr));
  EXPECT_TRUE(test::MatricesNear(r, s.r0, 1e-15));
  // Move each block by a known tangent step: the residual moves by J times it.
  Eigen::VectorXd d(9);
  d << 0.1, -0.2, 0.05, 1.0, 2.0, -3.0, 0.02, 0.0, -0.1;
  s.qm.Plus(s.q_lin.data(), d.data(), q.data());
  p = s.p_lin + d.segment<3>(3);
  s.eq.Plus(s.q2_lin.data(), d.data() + 6, q2.data());
  ASSERT_TRUE(s.f->Evaluate(params, r.data(), nullptr));
  EXPECT_TRUE(test::MatricesNear(r, s.r0 + s.J * d, 1e-12));
}

TEST(MarginalizationFactor, GradientChecker) {
  test::Random rng(42);
  for (int trial = 0; trial < 10; ++trial) {
    Prior s(&rng);
    const std::vector<const ceres::Manifold*> manifolds = {&s.qm, nullptr, &s.eq};
    Eigen::Vector4d q, q2;
    const Eigen::Vector3d d1 = rng.Uniform(0, 1.0) * rng.UnitVec3(), d2 = rng.Uniform(0, 1.0) * rng.UnitVec3();
    s.qm.Plus(s.q_lin.data(), d1.data(), q.data());
    s.eq.Plus(s.q2_lin.data(), d2.data(), q2.data());
    Eigen::Vector3d p = s.p_lin + rng.UniformVec3(-5, 5);
    double* params[3] = {q.data(), p.data(), q2.data()};
    ceres::GradientChecker checker(s.f.get(), &manifolds, ceres::NumericDiffOptions{});
    ceres::GradientChecker::ProbeResults res;
    EXPECT_TRUE(checker.Probe(params, 1e-6, &res)) << res.error_log;
  }
}

TEST(MarginalizationFactor, CreateRejectsSizeMismatch) {
  std::vector<MarginalizationFactor::Block> blocks(1);
  blocks[0].x_lin = {1.0, 2.0, 3.0};
  EXPECT_THROW(MarginalizationFactor::Create(blocks, Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(2, 4)),
               std::invalid_argument);
  RightQuaternionManifold qm;
  blocks[0].manifold = &qm;  // ambient 4 != 3
  EXPECT_THROW(MarginalizationFactor::Create(blocks, Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
