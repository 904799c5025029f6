// The templated maths instantiated with ceres::Jet (what the autodiff factors do): it compiles,
// the values equal the double versions, and the derivatives equal central differences of the
// double versions.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using J3 = ceres::Jet<double, 3>;
using Eigen::Vector3d;
using test::MatricesNear;

// Evaluate a function R^3 -> R^m with Jets seeded at x: value and 3-column derivative.
template <int M, typename F>
void JetEvaluate(F f, const Vector3d& x, Eigen::VectorXd* value, Eigen::MatrixXd* jac) {
  Eigen::Matrix<J3, 3, 1> xj;
  for (int i = 0; i < 3; ++i) xj(i) = J3(x(i), i);
  const Eigen::Matrix<J3, M, 1> y = f(xj);
  value->resize(M);
  jac->resize(M, 3);
  for (int r = 0; r < M; ++r) {
    (*value)(r) = y(r).a;
    jac->row(r) = y(r).v.transpose();
  }
}

template <typename T>
Eigen::Matrix<T, 9, 1> Flatten(const Eigen::Matrix<T, 3, 3>& M) {
  return Eigen::Map<const Eigen::Matrix<T, 9, 1>>(M.data());
}

template <int M, typename FJ, typename FD>
void ExpectJetMatchesDouble(FJ fj, FD fd, const Vector3d& x, double tol, double h = 1e-6) {
  Eigen::VectorXd v;
  Eigen::MatrixXd J;
  JetEvaluate<M>(fj, x, &v, &J);
  EXPECT_TRUE(MatricesNear(v, fd(x), 1e-15, 2e-13)) << "value at " << x.transpose();
  auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return fd(x + Vector3d(d)); };
  EXPECT_TRUE(MatricesNear(J, test::NumericalJacobian(f, 3, h), tol, tol))
      << "derivative at " << x.transpose();
}

TEST(Jet, So3FunctionsMatchDouble) {
  test::Random rng(21);
  for (int i = 0; i < 20; ++i) {
    // Generic angles and tiny ones (the Taylor branches must carry derivatives too).
    const Vector3d phi = (i % 4 == 0 ? 1e-5 : rng.Uniform(0.1, 3.0)) * rng.UnitVec3();
    ExpectJetMatchesDouble<9>(
        [](const auto& p) { return Flatten(so3::Exp(p)); },
        [](const Vector3d& p) -> Eigen::VectorXd { return Flatten(so3::Exp(p)); }, phi, 1e-8);
    ExpectJetMatchesDouble<3>(
        [](const auto& p) { return so3::Log(so3::Exp(p)); },
        [](const Vector3d& p) -> Eigen::VectorXd { return so3::Log(so3::Exp(p)); }, phi, 1e-7);
    ExpectJetMatchesDouble<9>(
        [](const auto& p) { return Flatten(so3::RightJacobian(p)); },
        [](const Vector3d& p) -> Eigen::VectorXd { return Flatten(so3::RightJacobian(p)); }, phi,
        1e-8);
    ExpectJetMatchesDouble<9>(
        [](const auto& p) { return Flatten(so3::RightJacobianInverse(p)); },
        [](const Vector3d& p) -> Eigen::VectorXd { return Flatten(so3::RightJacobianInverse(p)); },
        phi, 1e-7);
    ExpectJetMatchesDouble<4>(
        [](const auto& p) { return so3::ExpQuat(p).coeffs(); },
        [](const Vector3d& p) -> Eigen::VectorXd { return so3::ExpQuat(p).coeffs(); }, phi, 1e-8);
  }
  // Euler angles of a rotation built from Euler angles.
  ExpectJetMatchesDouble<3>(
      [](const auto& e) {
        using T = typename std::decay_t<decltype(e)>::Scalar;
        const auto a = so3::EulerFromMatrix(so3::MatrixFromEuler<T>(e(0), e(1), e(2)));
        return Eigen::Matrix<T, 3, 1>(a.yaw, a.pitch, a.roll);
      },
      [](const Vector3d& e) -> Eigen::VectorXd {
        const auto a = so3::EulerFromMatrix(so3::MatrixFromEuler(e(0), e(1), e(2)));
        return Vector3d(a.yaw, a.pitch, a.roll);
      },
      Vector3d(0.5, -0.3, 1.2), 1e-8);
}

TEST(Jet, EarthFunctionsMatchDouble) {
  const Vector3d llh(0.8, -2.1, 350.0);  // lat, lon (rad), h (m)
  ExpectJetMatchesDouble<3>(
      [](const auto& x) {
        using T = typename std::decay_t<decltype(x)>::Scalar;
        return earth::GeodeticToEcef(earth::GeodeticT<T>{x(0), x(1), x(2)});
      },
      [](const Vector3d& x) -> Eigen::VectorXd {
        return earth::GeodeticToEcef(earth::Geodetic{x(0), x(1), x(2)});
      },
      llh, 1e-5);
  const Vector3d r_e = earth::GeodeticToEcef(earth::Geodetic{llh(0), llh(1), llh(2)});
  ExpectJetMatchesDouble<3>(
      [](const auto& r) {
        using T = typename std::decay_t<decltype(r)>::Scalar;
        const auto g = earth::EcefToGeodetic<T>(r);
        return Eigen::Matrix<T, 3, 1>(g.lat * T(1e6), g.lon * T(1e6), g.h);  // scaled to ~1/m
      },
      [](const Vector3d& r) -> Eigen::VectorXd {
        const auto g = earth::EcefToGeodetic<double>(r);
        return Vector3d(g.lat * 1e6, g.lon * 1e6, g.h);
      },
      r_e, 1e-7, /*h=*/1e-2);  // ECEF inputs are ~6e6 m: a step of 1 cm, not 1 um
  ExpectJetMatchesDouble<3>(
      [](const auto& r) { return earth::NormalGravityEcef(r); },
      [](const Vector3d& r) -> Eigen::VectorXd { return earth::NormalGravityEcef<double>(r); }, r_e,
      1e-11, /*h=*/1.0);  // gravity gradient ~3e-6 /s^2: differences over 2 m
  ExpectJetMatchesDouble<3>(
      [](const auto& x) { return earth::NormalGravityNed(x(0), x(2)); },
      [](const Vector3d& x) -> Eigen::VectorXd { return earth::NormalGravityNed(x(0), x(2)); }, llh,
      1e-8);
}

}  // namespace
}  // namespace seanav
