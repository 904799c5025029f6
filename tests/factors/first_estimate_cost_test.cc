// FirstEstimateCost: the residual and the free blocks' Jacobians at the current values, the held
// blocks' at their linearization point, checked against the inner cost evaluated there and, for
// the quaternion's tangent Jacobian, against central differences of the residual at x_lin.
#include "seanav/factors/first_estimate_cost.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <vector>

#include "seanav/core/so3.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {
namespace {

// r = R(q) (a * a) + [c]x a + c: nonlinear in every block. q in Eigen's order [x, y, z, w].
struct Residual {
  template <typename T>
  bool operator()(const T* a, const T* q, const T* c, T* r) const {
    const T wxyz[4] = {q[3], q[0], q[1], q[2]};
    const T aa[3] = {a[0] * a[0], a[1] * a[1], a[2] * a[2]};
    T ra[3];
    ceres::QuaternionRotatePoint(wxyz, aa, ra);
    T cross[3];
    ceres::CrossProduct(c, a, cross);
    for (int i = 0; i < 3; ++i) r[i] = ra[i] + cross[i] + c[i];
    return true;
  }
};

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Values {
  Eigen::Vector3d a, c;
  Eigen::Vector4d q;
};

// Residual and Jacobians (ambient) of `f` at v.
void Evaluate(const ceres::CostFunction& f, const Values& v, Eigen::Vector3d* r,
              std::vector<RowMajor>* J) {
  const double* p[3] = {v.a.data(), v.q.data(), v.c.data()};
  J->assign({RowMajor(3, 3), RowMajor(3, 4), RowMajor(3, 3)});
  double* jp[3] = {(*J)[0].data(), (*J)[1].data(), (*J)[2].data()};
  ASSERT_TRUE(f.Evaluate(p, r->data(), jp));
}

TEST(FirstEstimateCost, HeldBlocksAtTheirLinearizationPointTheRestAtTheCurrentValues) {
  const RightQuaternionManifold qm;
  const auto inner =
      std::make_unique<ceres::AutoDiffCostFunction<Residual, 3, 3, 4, 3>>(new Residual());
  const Values lin{
      {0.3, -1.2, 0.7}, {2.0, 0.5, -0.4}, so3::ExpQuat(Eigen::Vector3d(0.4, -0.9, 1.3)).coeffs()};
  // The current values: away from lin in every block.
  const Values cur{
      {0.5, -1.0, 0.2}, {1.5, 0.9, -0.1}, so3::ExpQuat(Eigen::Vector3d(0.1, -0.6, 1.9)).coeffs()};
  std::vector<FirstEstimateCost::Block> held(2);
  held[0].x_lin.assign(lin.a.data(), lin.a.data() + 3);
  held[1].x_lin.assign(lin.q.data(), lin.q.data() + 4);
  held[1].manifold = &qm;
  const FirstEstimateCost f(inner.get(), held);

  Eigen::Vector3d r, r_inner;
  std::vector<RowMajor> J, J_inner, J_lin;
  Evaluate(f, cur, &r, &J);
  Evaluate(*inner, cur, &r_inner, &J_inner);
  // The residual and the free block (c): the inner's at the current values.
  EXPECT_TRUE(r.isApprox(r_inner, 1e-15));
  EXPECT_TRUE(J[2].isApprox(J_inner[2], 1e-15));
  // The held blocks: the inner's with a and q at lin, c at its current value.
  const Values mixed{lin.a, cur.c, lin.q};
  Eigen::Vector3d r_mixed;
  Evaluate(*inner, mixed, &r_mixed, &J_lin);
  EXPECT_TRUE(J[0].isApprox(J_lin[0], 1e-14));
  EXPECT_FALSE(J[0].isApprox(J_inner[0], 1e-3));  // the test would see a plain Jacobian
  // The quaternion: what Ceres makes of it at the current value (times PlusJacobian there) is the
  // tangent Jacobian at lin, checked by central differences of the residual on the right.
  RowMajor plus_cur(4, 3);
  ASSERT_TRUE(qm.PlusJacobian(cur.q.data(), plus_cur.data()));
  const RowMajor tangent = J[1] * plus_cur;
  RowMajor numeric(3, 3);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = h;
    Values up = mixed, down = mixed;
    ASSERT_TRUE(qm.Plus(lin.q.data(), d.data(), up.q.data()));
    const Eigen::Vector3d md = -d;
    ASSERT_TRUE(qm.Plus(lin.q.data(), md.data(), down.q.data()));
    Eigen::Vector3d ru, rd;
    std::vector<RowMajor> unused;
    Evaluate(*inner, up, &ru, &unused);
    Evaluate(*inner, down, &rd, &unused);
    numeric.col(k) = (ru - rd) / (2 * h);
  }
  EXPECT_LT((tangent - numeric).cwiseAbs().maxCoeff(), 1e-8) << tangent << "\n" << numeric;
}

TEST(FirstEstimateCost, AnyManifoldGivesTheTangentJacobianAtTheLinearizationPoint) {
  // A manifold other than the quaternion (the general path): the first block with its third
  // coordinate held constant.
  const ceres::SubsetManifold subset(3, {2});
  const auto inner =
      std::make_unique<ceres::AutoDiffCostFunction<Residual, 3, 3, 4, 3>>(new Residual());
  const Values lin{
      {0.3, -1.2, 0.7}, {2.0, 0.5, -0.4}, so3::ExpQuat(Eigen::Vector3d(0.4, -0.9, 1.3)).coeffs()};
  const Values cur{{0.5, -1.0, 0.7}, {1.5, 0.9, -0.1}, lin.q};
  std::vector<FirstEstimateCost::Block> held(1);
  held[0].x_lin.assign(lin.a.data(), lin.a.data() + 3);
  held[0].manifold = &subset;
  const FirstEstimateCost f(inner.get(), held);
  Eigen::Vector3d r, r_lin;
  std::vector<RowMajor> J, J_lin;
  Evaluate(f, cur, &r, &J);
  Evaluate(*inner, Values{lin.a, cur.c, cur.q}, &r_lin, &J_lin);
  RowMajor plus_cur(3, 2), plus_lin(3, 2);
  ASSERT_TRUE(subset.PlusJacobian(cur.a.data(), plus_cur.data()));
  ASSERT_TRUE(subset.PlusJacobian(lin.a.data(), plus_lin.data()));
  EXPECT_TRUE((J[0] * plus_cur).isApprox(J_lin[0] * plus_lin, 1e-14));
}

TEST(FirstEstimateCost, WithoutJacobiansOrHeldBlocksItIsTheInnerCost) {
  const auto inner =
      std::make_unique<ceres::AutoDiffCostFunction<Residual, 3, 3, 4, 3>>(new Residual());
  const Values cur{
      {0.5, -1.0, 0.2}, {1.5, 0.9, -0.1}, so3::ExpQuat(Eigen::Vector3d(0.1, -0.6, 1.9)).coeffs()};
  const FirstEstimateCost none(inner.get(), {});
  Eigen::Vector3d r, r_inner;
  std::vector<RowMajor> J, J_inner;
  Evaluate(none, cur, &r, &J);
  Evaluate(*inner, cur, &r_inner, &J_inner);
  EXPECT_EQ(r, r_inner);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(J[b], J_inner[b]);
  // No Jacobians asked: only the residual.
  std::vector<FirstEstimateCost::Block> held(1);
  held[0].x_lin = {9.0, 9.0, 9.0};
  const FirstEstimateCost f(inner.get(), held);
  const double* p[3] = {cur.a.data(), cur.q.data(), cur.c.data()};
  Eigen::Vector3d r2;
  ASSERT_TRUE(f.Evaluate(p, r2.data(), nullptr));
  EXPECT_EQ(r2, r_inner);
}

TEST(FirstEstimateCost, RefusesHeldBlocksThatDoNotMatch) {
  const RightQuaternionManifold qm;
  const auto inner =
      std::make_unique<ceres::AutoDiffCostFunction<Residual, 3, 3, 4, 3>>(new Residual());
  std::vector<FirstEstimateCost::Block> wrong_size(1);
  wrong_size[0].x_lin = {1.0, 2.0};
  EXPECT_THROW(FirstEstimateCost(inner.get(), wrong_size), std::invalid_argument);
  std::vector<FirstEstimateCost::Block> wrong_manifold(1);
  wrong_manifold[0].x_lin = {1.0, 2.0, 3.0};
  wrong_manifold[0].manifold = &qm;  // ambient 4 on a block of 3
  EXPECT_THROW(FirstEstimateCost(inner.get(), wrong_manifold), std::invalid_argument);
  EXPECT_THROW(FirstEstimateCost(inner.get(), std::vector<FirstEstimateCost::Block>(4)),
               std::invalid_argument);
  EXPECT_THROW(FirstEstimateCost(nullptr, {}), std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
