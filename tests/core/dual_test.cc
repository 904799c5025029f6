// seanav::Dual against two independent references: ceres::Jet (the same first-order arithmetic,
// written by others) and central differences; first scalar functions, then the templated maths
// the measurement models use (SO(3), geodetic conversions) through Eigen.
#include "seanav/core/dual.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using D2 = Dual<2>;
using J2 = ceres::Jet<double, 2>;

// One function of two variables, written once and instantiated three times.
struct Fn {
  const char* name;
  std::function<D2(const D2&, const D2&)> dual;
  std::function<J2(const J2&, const J2&)> jet;
  std::function<double(double, double)> value;
};

#define SEANAV_FN(expr)                                                                   \
  Fn {                                                                                    \
#expr, [](const D2& x, const D2& y) { (void)x; (void)y; return expr; },                 \
        [](const J2& x, const J2& y) {                                                      \
          (void)x;                                                                          \
          (void)y;                                                                          \
          using ceres::abs;                                                                 \
          using ceres::acos;                                                                \
          using ceres::asin;                                                                \
          using ceres::atan;                                                                \
          using ceres::atan2;                                                               \
          using ceres::cos;                                                                 \
          using ceres::exp;                                                                 \
          using ceres::hypot;                                                               \
          using ceres::log;                                                                 \
          using ceres::pow;                                                                 \
          using ceres::sin;                                                                 \
          using ceres::sqrt;                                                                \
          using ceres::tan;                                                                 \
          return expr;                                                                      \
        },                                                                                  \
        [](double x, double y) {                                                            \
          (void)x;                                                                          \
          (void)y;                                                                          \
          using std::abs;                                                                   \
          using std::acos;                                                                  \
          using std::asin;                                                                  \
          using std::atan;                                                                  \
          using std::atan2;                                                                 \
          using std::cos;                                                                   \
          using std::exp;                                                                   \
          using std::hypot;                                                                 \
          using std::log;                                                                   \
          using std::pow;                                                                   \
          using std::sin;                                                                   \
          using std::sqrt;                                                                  \
          using std::tan;                                                                   \
          return expr;                                                                      \
        } \
  }

std::vector<Fn> Functions() {
  return {
      SEANAV_FN(x + y),
      SEANAV_FN(x - 2.0 * y),
      SEANAV_FN(x * y),
      SEANAV_FN(x / y),
      SEANAV_FN(3.0 / x + y / 4.0),
      SEANAV_FN(-x + (1.5 - y)),
      SEANAV_FN(sqrt(x * x + y)),
      SEANAV_FN(sin(x) * cos(y)),
      SEANAV_FN(tan(0.3 * x)),
      SEANAV_FN(asin(0.4 * x) + acos(0.3 * y)),
      SEANAV_FN(atan(x * y)),
      SEANAV_FN(atan2(y, x)),
      SEANAV_FN(atan2(-y, -x)),
      SEANAV_FN(exp(0.5 * x) * log(y)),
      SEANAV_FN(abs(x - y)),
      SEANAV_FN(pow(x, 2.5) * y),
      SEANAV_FN(hypot(x, y)),
  };
}
#undef SEANAV_FN

TEST(Dual, ScalarFunctionsMatchCeresJetAndCentralDifferences) {
  test::Random rnd(7);
  for (const Fn& f : Functions()) {
    for (int trial = 0; trial < 20; ++trial) {
      const double x0 = rnd.Uniform(0.5, 2.0), y0 = rnd.Uniform(0.2, 1.5);
      const D2 d = f.dual(D2(x0, 0), D2(y0, 1));
      const J2 j = f.jet(J2(x0, 0), J2(y0, 1));
      EXPECT_DOUBLE_EQ(d.a, j.a) << f.name;
      EXPECT_NEAR(d.v(0), j.v(0), 1e-13 * (1 + std::abs(j.v(0)))) << f.name;
      EXPECT_NEAR(d.v(1), j.v(1), 1e-13 * (1 + std::abs(j.v(1)))) << f.name;
      const double h = 1e-6;
      const double gx = (f.value(x0 + h, y0) - f.value(x0 - h, y0)) / (2 * h);
      const double gy = (f.value(x0, y0 + h) - f.value(x0, y0 - h)) / (2 * h);
      EXPECT_NEAR(d.v(0), gx, 1e-7 * (1 + std::abs(gx))) << f.name;
      EXPECT_NEAR(d.v(1), gy, 1e-7 * (1 + std::abs(gy))) << f.name;
    }
  }
}

TEST(Dual, ComparisonsAndBranchesFollowTheValue) {
  const D2 x(0.3, 0), y(0.7, 1);
  EXPECT_TRUE(x < y);
  EXPECT_TRUE(x <= 0.3);
  EXPECT_TRUE(0.5 > x);
  EXPECT_TRUE(y >= y);
  EXPECT_TRUE(x != y);
  EXPECT_FALSE(x == 0.31);
  EXPECT_EQ(abs(-x).v(0), 1.0);  // d|x|/dx at -0.3 through the negative branch
  EXPECT_EQ(ValueOf(x), 0.3);
  EXPECT_TRUE(isfinite(x));
  EXPECT_FALSE(isfinite(D2(std::numeric_limits<double>::infinity())));
}

template <typename T, typename Fun>
Eigen::MatrixXd JacobianOf(const Fun& f, const Eigen::VectorXd& x0) {
  constexpr int kN = 3;
  Eigen::Matrix<T, kN, 1> x;
  for (int i = 0; i < kN; ++i) x(i) = T(x0(i), i);
  const auto y = f(x);
  Eigen::MatrixXd J(y.rows(), kN);
  for (int r = 0; r < y.rows(); ++r) J.row(r) = y(r).v.transpose();
  return J;
}

TEST(Dual, TemplatedMathsThroughEigenMatchCeresJet) {
  using D3 = Dual<3>;
  using J3 = ceres::Jet<double, 3>;
  test::Random rnd(8);
  for (int trial = 0; trial < 20; ++trial) {
    // Rotation: Exp, then the quaternion and its Log, composed with a fixed rotation.
    const Eigen::Vector3d phi = rnd.UniformVec3(-2.0, 2.0);
    const Eigen::Matrix3d R0 = so3::Exp(Eigen::Vector3d(rnd.UniformVec3(-3, 3)));
    auto rot = [&](const auto& p) {
      using T = typename std::decay_t<decltype(p)>::Scalar;
      const so3::Mat3<T> R = R0.cast<T>() * so3::Exp(p);
      const so3::Vec3<T> back = so3::Log(R);
      Eigen::Matrix<T, 12, 1> out;
      out << Eigen::Map<const Eigen::Matrix<T, 9, 1>>(R.data()), back;
      return out;
    };
    const Eigen::MatrixXd Jd = JacobianOf<D3>(rot, phi), Jj = JacobianOf<J3>(rot, phi);
    EXPECT_TRUE(test::MatricesNear(Jd, Jj, 1e-12));
    const Eigen::MatrixXd Jn = test::NumericalJacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return rot(Eigen::Vector3d(phi + d)); },
        3);
    EXPECT_TRUE(test::MatricesNear(Jd, Jn, 1e-7));

    // Geodetic: ECEF to latitude, longitude, height (iterative, atan2, sqrt, sin, cos), then the
    // n-frame there.
    const Eigen::Vector3d r0 = earth::GeodeticToEcef(
        earth::Geodetic{rnd.Uniform(-1.4, 1.4), rnd.Uniform(-3, 3), rnd.Uniform(-100, 1e4)});
    auto geo = [&](const auto& r) {
      using T = typename std::decay_t<decltype(r)>::Scalar;
      const earth::GeodeticT<T> g = earth::EcefToGeodetic<T>(r);
      const earth::Mat3<T> C = earth::RotationEcefFromNed<T>(g.lat, g.lon);
      Eigen::Matrix<T, 6, 1> out;
      out << g.lat, g.lon, g.h, C(0, 0), C(1, 2), C(2, 1);
      return out;
    };
    EXPECT_TRUE(test::MatricesNear(JacobianOf<D3>(geo, r0), JacobianOf<J3>(geo, r0), 1e-12));
  }
}

}  // namespace
}  // namespace seanav
