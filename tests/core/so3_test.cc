// SO(3): identities on random samples, near 0 and near pi; every analytic Jacobian against
// central differences; the integral kernels against numerical quadrature; Euler angles with
// gimbal lock.
#include "seanav/core/so3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using so3::Exp;
using so3::Hat;
using so3::Log;
using test::MatricesNear;
using test::NumericalJacobian;

// Rotation vectors covering small, generic and near-pi angles.
std::vector<Vector3d> SampleRotationVectors(std::uint64_t seed, int n) {
  test::Random rng(seed);
  std::vector<Vector3d> out;
  const double angles[] = {0.0, 1e-12, 1e-9, 1e-6,        1e-4,        1e-3,       0.1,
                           1.0, 2.0,   3.0,  M_PI - 1e-3, M_PI - 1e-6, M_PI - 1e-9};
  for (double a : angles) out.push_back(a * rng.UnitVec3());
  for (int i = 0; i < n; ++i) out.push_back(rng.Uniform(0.0, M_PI - 1e-3) * rng.UnitVec3());
  return out;
}

TEST(So3, HatVeeAndCrossProduct) {
  test::Random rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vector3d w = rng.UniformVec3(-5, 5), v = rng.UniformVec3(-5, 5);
    EXPECT_TRUE(MatricesNear(Hat(w) * v, w.cross(v), 1e-14));
    EXPECT_TRUE(MatricesNear(so3::Vee(Hat(w)), w, 0.0));
    EXPECT_TRUE(MatricesNear(Hat(w).transpose(), -Hat(w), 0.0));
  }
}

TEST(So3, ExpIsARotationAndMatchesAngleAxis) {
  for (const Vector3d& phi : SampleRotationVectors(2, 200)) {
    const Matrix3d R = Exp(phi);
    EXPECT_TRUE(MatricesNear(R.transpose() * R, Matrix3d::Identity(), 4e-15));
    EXPECT_NEAR(R.determinant(), 1.0, 4e-15);
    // Independent reference: Eigen's AngleAxis.
    const double a = phi.norm();
    const Matrix3d R_ref =
        a > 0 ? Eigen::AngleAxisd(a, phi / a).toRotationMatrix() : Matrix3d::Identity();
    EXPECT_TRUE(MatricesNear(R, R_ref, 4e-15)) << "phi = " << phi.transpose();
    EXPECT_TRUE(MatricesNear(so3::ExpQuat(phi).toRotationMatrix(), R, 4e-15));
  }
}

TEST(So3, LogInvertsExpIncludingNearZeroAndPi) {
  for (const Vector3d& phi : SampleRotationVectors(3, 500)) {
    const Matrix3d R = Exp(phi);
    EXPECT_TRUE(MatricesNear(Exp(Log(R)), R, 2e-15)) << "phi = " << phi.transpose();
    // Log(Exp(phi)) = phi for |phi| < pi; near pi the axis is recovered to ~1e-8 relative
    // (the rotation itself to rounding, checked above).
    const double tol = phi.norm() > 3.14 ? 1e-7 : 1e-14;
    EXPECT_TRUE(MatricesNear(Log(R), phi, tol, 1e-14)) << "phi = " << phi.transpose();
  }
  // Exactly pi: Log gives an angle of pi about the right axis (either sign).
  const Vector3d axis = Vector3d(1, -2, 0.5).normalized();
  const Vector3d phi = Log(Exp(M_PI * axis));
  EXPECT_NEAR(phi.norm(), M_PI, 1e-14);
  EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-14);
}

TEST(So3, LogQuatFoldsTheSignOfW) {
  const Quaterniond q = so3::ExpQuat(Vector3d(0.3, -0.2, 0.1));
  Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_TRUE(MatricesNear(so3::LogQuat(minus_q), so3::LogQuat(q), 1e-15));
}

TEST(So3, RightJacobianTimesInverseIsIdentity) {
  for (const Vector3d& phi : SampleRotationVectors(4, 200)) {
    EXPECT_TRUE(MatricesNear(so3::RightJacobian(phi) * so3::RightJacobianInverse(phi),
                             Matrix3d::Identity(), 1e-13))
        << "phi = " << phi.transpose();
    EXPECT_TRUE(MatricesNear(so3::LeftJacobian(phi), so3::RightJacobian(phi).transpose(), 4e-16));
    EXPECT_TRUE(MatricesNear(so3::LeftJacobian(phi), Exp(phi) * so3::RightJacobian(phi), 4e-15));
  }
}

// Analytic Jacobians against central differences (through the shared helper).
TEST(So3, JacobiansAgainstCentralDifferences) {
  test::Random rng(5);
  std::vector<Vector3d> samples;
  for (double a : {1e-5, 0.3, 1.5, 2.8}) samples.push_back(a * rng.UnitVec3());
  for (int i = 0; i < 20; ++i) samples.push_back(rng.Uniform(0.0, 3.0) * rng.UnitVec3());
  for (const Vector3d& phi : samples) {
    const Matrix3d R = Exp(phi);
    // Exp(phi + d) = Exp(phi) Exp(Jr d)  =>  d/dd Log(Exp(phi)^T Exp(phi + d)) = Jr.
    auto fr = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(R.transpose() * Exp(phi + Vector3d(d)));
    };
    EXPECT_TRUE(MatricesNear(NumericalJacobian(fr, 3), so3::RightJacobian(phi), 1e-8))
        << "phi = " << phi.transpose();
    auto fl = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(Exp(phi + Vector3d(d)) * R.transpose());
    };
    EXPECT_TRUE(MatricesNear(NumericalJacobian(fl, 3), so3::LeftJacobian(phi), 1e-8));
    // Log(Exp(phi) Exp(d)) = phi + Jr^-1 d.
    auto fi = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(R * Exp(Vector3d(d))) - phi;
    };
    EXPECT_TRUE(MatricesNear(NumericalJacobian(fi, 3), so3::RightJacobianInverse(phi), 1e-7));
    auto fli = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(Exp(Vector3d(d)) * R) - phi;
    };
    EXPECT_TRUE(MatricesNear(NumericalJacobian(fli, 3), so3::LeftJacobianInverse(phi), 1e-7));
  }
}

// Composite Simpson's rule on [0, 1] with many nodes: an independent evaluation of the kernels.
template <typename F>
Matrix3d Simpson(F f, int n = 2000) {
  Matrix3d sum = f(0.0) + f(1.0);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(static_cast<double>(i) / n);
  return sum / (3.0 * n);
}

TEST(So3, KernelsMatchQuadrature) {
  for (const Vector3d& phi : SampleRotationVectors(6, 30)) {
    const Matrix3d Jl = Simpson([&](double s) -> Matrix3d { return Exp(s * phi); });
    const Matrix3d G2 = Simpson([&](double s) -> Matrix3d { return (1.0 - s) * Exp(s * phi); });
    EXPECT_TRUE(MatricesNear(so3::LeftJacobian(phi), Jl, 1e-12)) << phi.transpose();
    EXPECT_TRUE(MatricesNear(so3::Gamma2(phi), G2, 1e-12)) << phi.transpose();
    Matrix3d Jl2, G22;
    so3::LeftJacobianAndGamma2(phi, &Jl2, &G22);
    EXPECT_TRUE(MatricesNear(Jl2, so3::LeftJacobian(phi), 1e-15));
    EXPECT_TRUE(MatricesNear(G22, so3::Gamma2(phi), 1e-15));
  }
}

TEST(So3, SmallAngleBranchesAreContinuous) {
  // Just either side of the Taylor threshold the closed form and the series agree.
  const Vector3d axis = Vector3d(0.2, -0.7, 0.4).normalized();
  const double t = std::sqrt(so3::kSmallAngleSq);
  const Vector3d lo = t * (1 - 1e-9) * axis, hi = t * (1 + 1e-9) * axis;
  EXPECT_TRUE(MatricesNear(Exp(lo), Exp(hi), 1e-12));
  EXPECT_TRUE(MatricesNear(so3::RightJacobian(lo), so3::RightJacobian(hi), 1e-12));
  EXPECT_TRUE(MatricesNear(so3::RightJacobianInverse(lo), so3::RightJacobianInverse(hi), 1e-12));
  EXPECT_TRUE(MatricesNear(so3::Gamma2(lo), so3::Gamma2(hi), 1e-12));
  EXPECT_TRUE(MatricesNear(so3::ExpQuat(lo).coeffs(), so3::ExpQuat(hi).coeffs(), 1e-12));
}

TEST(So3, QuaternionMatrixRoundTrip) {
  for (const Vector3d& phi : SampleRotationVectors(7, 200)) {
    const Matrix3d R = Exp(phi);
    const Quaterniond q = so3::QuatFromMatrix(R);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_TRUE(MatricesNear(q.toRotationMatrix(), R, 2e-15));
  }
}

TEST(So3, EulerKnownValues) {
  // Heading 90 deg (east): the body forward axis points east in NED.
  const Matrix3d R = so3::MatrixFromEuler(M_PI / 2, 0.0, 0.0);
  EXPECT_TRUE(MatricesNear(R * Vector3d::UnitX(), Vector3d::UnitY(), 1e-15));
  // Pitch up 30 deg: forward axis points up (negative down).
  const Matrix3d P = so3::MatrixFromEuler(0.0, M_PI / 6, 0.0);
  EXPECT_TRUE(MatricesNear(P * Vector3d::UnitX(), Vector3d(std::cos(M_PI / 6), 0, -0.5), 1e-15));
  // Roll right 20 deg: the right wing (y) tips down.
  const Matrix3d B = so3::MatrixFromEuler(0.0, 0.0, 0.349);
  EXPECT_GT((B * Vector3d::UnitY())(2), 0.0);
  // ZYX order: R = Rz Ry Rx with the elementary rotations from Exp.
  const double y = 0.7, p = -0.4, r = 1.1;
  EXPECT_TRUE(MatricesNear(so3::MatrixFromEuler(y, p, r),
                           Exp(Vector3d(0, 0, y)) * Exp(Vector3d(0, p, 0)) * Exp(Vector3d(r, 0, 0)),
                           1e-15));
}

TEST(So3, EulerRoundTripAndGimbalLock) {
  test::Random rng(8);
  for (int i = 0; i < 500; ++i) {
    const double y = rng.Uniform(-M_PI, M_PI), p = rng.Uniform(-1.5, 1.5),
                 r = rng.Uniform(-M_PI, M_PI);
    const auto e = so3::EulerFromMatrix(so3::MatrixFromEuler(y, p, r));
    EXPECT_NEAR(so3::WrapAngle(e.yaw - y), 0.0, 1e-13);
    EXPECT_NEAR(e.pitch, p, 1e-13);
    EXPECT_NEAR(so3::WrapAngle(e.roll - r), 0.0, 1e-13);
    const auto eq = so3::EulerFromQuat(so3::QuatFromEuler(y, p, r));
    EXPECT_NEAR(so3::WrapAngle(eq.yaw - y), 0.0, 1e-13);
  }
  // At pitch = +-90 deg only yaw -+ roll is defined: the angles returned must rebuild R.
  for (double p : {M_PI / 2, -M_PI / 2, M_PI / 2 - 1e-9}) {
    for (int i = 0; i < 50; ++i) {
      const Matrix3d R = so3::MatrixFromEuler(rng.Uniform(-3, 3), p, rng.Uniform(-3, 3));
      const auto e = so3::EulerFromMatrix(R);
      EXPECT_NEAR(std::abs(e.pitch), M_PI / 2, 1e-8);
      EXPECT_TRUE(MatricesNear(so3::MatrixFromEuler(e.yaw, e.pitch, e.roll), R, 1e-8));
    }
  }
}

TEST(So3, WrapAngle) {
  EXPECT_DOUBLE_EQ(so3::WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(so3::WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(so3::WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(so3::WrapAngle(-7.0), -7.0 + 2 * M_PI, 1e-15);
}

}  // namespace
}  // namespace seanav
