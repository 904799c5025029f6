// MarginalizationFactor: r0 at the linearization point, first-order behaviour, GradientChecker
// with our quaternion manifold, a Euclidean block and a Ceres manifold (numeric fallback).
#include "seanav/factors/marginalization_factor.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <memory>

#include "factor_test_util.h"
#include "seanav/core/so3.h"
#include "seanav/factors/imu_factor.h"
#include "seanav/factors/prior_factor.h"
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
    const Eigen::Vector3d d1 = rng.Uniform(0, 1.0) * rng.UnitVec3(),
                          d2 = rng.Uniform(0, 1.0) * rng.UnitVec3();
    s.qm.Plus(s.q_lin.data(), d1.data(), q.data());
    s.eq.Plus(s.q2_lin.data(), d2.data(), q2.data());
    Eigen::Vector3d p = s.p_lin + rng.UniformVec3(-5, 5);
    double* params[3] = {q.data(), p.data(), q2.data()};
    ceres::GradientChecker checker(s.f.get(), &manifolds, ceres::NumericDiffOptions{});
    EXPECT_TRUE(test_util::ProbeOk(checker, params, 1e-6));
  }
}

// Three states chained by IMU factors with a prior on the first. Marginalizing state 0 at the
// joint optimum (Schur complement of the linearized system, from Problem::Evaluate) and solving
// the reduced problem (marginal prior + IMU 1-2) from a perturbed start must give back the same
// states 1 and 2: the marginal prior keeps the optimum stationary.
TEST(MarginalizationFactor, MarginalizingAStateKeepsTheOptimum) {
  using test_util::StateBlocks;
  test::Random rng(43);
  PreintegrationOptions o;
  ImuState truth0 = test_util::RandomState(&rng);
  truth0.bias = ImuBias{};
  const Preintegrator p01 = test_util::OneSecond(o), p12 = test_util::OneSecond(o);
  const ImuState truth1 = PredictState(p01, truth0), truth2 = PredictState(p12, truth1);
  // A prior that disagrees with the truth, so the optimum is not the truth and residuals are
  // non-zero there.
  ImuState prior0 = truth0;
  prior0.p_w += Eigen::Vector3d(0.3, -0.2, 0.1);
  prior0.v_w += Eigen::Vector3d(0.05, 0.02, -0.01);
  Matrix15d prior_cov = Matrix15d::Identity();
  prior_cov.diagonal() << 1, 1, 1, 1e-4, 1e-4, 1e-4, 0.01, 0.01, 0.01, 1e-6, 1e-6, 1e-6, 1e-4, 1e-4,
      1e-4;
  RightQuaternionManifold qm;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.max_num_iterations = 30;

  StateBlocks b0(prior0), b1(truth1), b2(truth2);
  ceres::Problem full(po);
  std::vector<double*> p0 = b0.Pointers(), p1 = b1.Pointers(), p2 = b2.Pointers();
  std::vector<double*> p01v = p0, p12v = p1;
  p01v.insert(p01v.end(), p1.begin(), p1.end());
  p12v.insert(p12v.end(), p2.begin(), p2.end());
  ceres::ResidualBlockId prior_id =
      full.AddResidualBlock(PriorFactor::Create(prior0, prior_cov), nullptr, p0);
  ceres::ResidualBlockId imu01_id = full.AddResidualBlock(ImuFactor::Create(p01), nullptr, p01v);
  full.AddResidualBlock(ImuFactor::Create(p12), nullptr, p12v);
  for (double* q : {b0.q.data(), b1.q.data(), b2.q.data()}) full.SetManifold(q, &qm);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &full, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const ImuState opt1 = b1.State(), opt2 = b2.State();

  // Linearize the factors touching state 0 at the optimum; tangent Jacobian columns [x0, x1].
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = {prior_id, imu01_id};
  eo.parameter_blocks = p01v;
  std::vector<double> r;
  ceres::CRSMatrix crs;
  full.Evaluate(eo, nullptr, &r, nullptr, &crs);
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) Jd(i, crs.cols[k]) = crs.values[k];
  ASSERT_EQ(Jd.cols(), 30);
  const Eigen::VectorXd rv = Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<int>(r.size()));
  const Eigen::MatrixXd H = Jd.transpose() * Jd;
  const Eigen::VectorXd g = Jd.transpose() * rv;
  const Eigen::MatrixXd H00inv = H.topLeftCorner(15, 15).inverse();
  const Eigen::MatrixXd Hm =
      H.bottomRightCorner(15, 15) - H.bottomLeftCorner(15, 15) * H00inv * H.topRightCorner(15, 15);
  const Eigen::VectorXd gm = g.tail(15) - H.bottomLeftCorner(15, 15) * H00inv * g.head(15);
  // Square-root form: Hm = L L^T, J = L^T, r0 = L^-1 gm (so J^T r0 = gm, J^T J = Hm).
  const Eigen::LLT<Eigen::MatrixXd> llt(Hm);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Eigen::MatrixXd Jm = llt.matrixU();
  const Eigen::VectorXd r0 = llt.matrixL().solve(gm);

  std::vector<MarginalizationFactor::Block> blocks(5);
  for (int k = 0; k < 5; ++k) {
    const int n = k == 1 ? 4 : 3;
    blocks[k].x_lin.assign(p1[k], p1[k] + n);
    blocks[k].manifold = k == 1 ? &qm : nullptr;
  }
  // Reduced problem from a perturbed start.
  ImuState s1 = opt1, s2 = opt2;
  s1.p_w += Eigen::Vector3d(2, -1, 1);
  s1.q_wb = s1.q_wb * so3::ExpQuat(Eigen::Vector3d(0.02, -0.01, 0.03));
  s2.v_w += Eigen::Vector3d(0.3, 0.1, -0.2);
  StateBlocks c1(s1), c2(s2);
  std::vector<double*> q1 = c1.Pointers(), q2 = c2.Pointers(), q12 = q1;
  q12.insert(q12.end(), q2.begin(), q2.end());
  ceres::Problem reduced(po);
  reduced.AddResidualBlock(MarginalizationFactor::Create(blocks, r0, Jm), nullptr, q1);
  reduced.AddResidualBlock(ImuFactor::Create(p12), nullptr, q12);
  reduced.SetManifold(c1.q.data(), &qm);
  reduced.SetManifold(c2.q.data(), &qm);
  ceres::Solve(so, &reduced, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const ImuState red1 = c1.State(), red2 = c2.State();
  EXPECT_LT((red1.p_w - opt1.p_w).norm(), 1e-6) << summary.BriefReport();
  EXPECT_LT((red2.p_w - opt2.p_w).norm(), 1e-6);
  EXPECT_LT((red2.v_w - opt2.v_w).norm(), 1e-7);
  EXPECT_LT(so3::LogQuat(Eigen::Quaterniond(opt2.q_wb.conjugate() * red2.q_wb.normalized())).norm(),
            1e-8);
  EXPECT_LT((red2.bias.gyro - opt2.bias.gyro).norm(), 1e-9);
  // And the optimum differs from the truth (the prior was off), so this was not trivial.
  EXPECT_GT((opt1.p_w - truth1.p_w).norm(), 0.05);
}

TEST(MarginalizationFactor, CreateRejectsSizeMismatch) {
  std::vector<MarginalizationFactor::Block> blocks(1);
  blocks[0].x_lin = {1.0, 2.0, 3.0};
  EXPECT_THROW(
      MarginalizationFactor::Create(blocks, Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(2, 4)),
      std::invalid_argument);
  RightQuaternionManifold qm;
  blocks[0].manifold = &qm;  // ambient 4 != 3
  EXPECT_THROW(
      MarginalizationFactor::Create(blocks, Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Zero(2, 3)),
      std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
