// The state algebra (core/state.h): each retraction against its inverse, the conversions between
// the filter's error state and the smoother's tangent by central differences of the exact maps,
// and the covariance maps by Monte Carlo at large errors (20 deg of yaw), sampling in one
// convention and comparing the sample covariance in the other with the mapped one.
#include "seanav/core/state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

constexpr double kDeg = M_PI / 180.0;

EarthModel Earth(bool flat) {
  EarthModelOptions o;
  o.flat_earth = flat;
  o.origin = {59.5 * kDeg, 10.6 * kDeg, 0.0};
  return EarthModel(o);
}

// A state somewhere: high latitude (tan(lat) terms count), moving, pitched and rolled.
NominalState SomeState(bool flat, test::Random* rnd) {
  NominalState x;
  x.nav.t = 123'000'000'000;
  x.nav.pos_llh_or_ned =
      flat ? Eigen::Vector3d(rnd->UniformVec3(-2000, 2000))
           : Eigen::Vector3d(rnd->Uniform(-1.3, 1.3), rnd->Uniform(-3, 3), rnd->Uniform(-50, 200));
  x.nav.v_n = rnd->UniformVec3(-15, 15);
  x.nav.q_nb =
      so3::QuatFromEuler(rnd->Uniform(-3, 3), rnd->Uniform(-0.5, 0.5), rnd->Uniform(-0.7, 0.7));
  x.b_g = rnd->UniformVec3(-1e-3, 1e-3);
  x.b_a = rnd->UniformVec3(-0.05, 0.05);
  return x;
}

Vector15d RandomError(test::Random* rnd, double scale) {
  Vector15d d;
  d.segment<3>(0) = rnd->UniformVec3(-5, 5) * scale;
  d.segment<3>(3) = rnd->UniformVec3(-0.5, 0.5) * scale;
  d.segment<3>(6) = rnd->UniformVec3(-0.3, 0.3) * scale;
  d.segment<3>(9) = rnd->UniformVec3(-1e-4, 1e-4) * scale;
  d.segment<3>(12) = rnd->UniformVec3(-1e-2, 1e-2) * scale;
  return d;
}

TEST(StateAlgebra, RetractionsAndTheirInversesAgree) {
  test::Random rnd(1);
  for (bool flat : {false, true}) {
    const EarthModel earth = Earth(flat);
    for (int i = 0; i < 20; ++i) {
      const NominalState x = SomeState(flat, &rnd);
      const Vector15d dx = RandomError(&rnd, 1.0);
      // Filter: (x (+) dx) (-) x == dx.
      // (1e-8: positions go through ECEF, whose coordinates round at 1e-9 m.)
      EXPECT_TRUE(test::MatricesNear(ErrorBetween(earth, Retract(earth, x, dx), x), dx, 1e-8));
      // Smoother tangent: (s (+) d) (-) s == d.
      const ImuState s = ToImuState(earth, x);
      EXPECT_TRUE(test::MatricesNear(TangentBetween(TangentRetract(s, dx), s), dx, 1e-9));
      // States: to the world frame and back.
      const NominalState back = ToNominalState(earth, s, x.nav.t);
      EXPECT_TRUE(test::MatricesNear(ErrorBetween(earth, back, x), Vector15d::Zero(), 1e-8));
      EXPECT_EQ(back.nav.t, x.nav.t);
      // Finite errors: filter -> tangent -> filter.
      const Vector15d d_s = FilterErrorToTangent(earth, x, dx);
      EXPECT_TRUE(test::MatricesNear(TangentToFilterError(earth, x, d_s), dx, 1e-8));
    }
  }
}

TEST(StateAlgebra, WorldStateOfTheFilterStateIsTheConventionsOne) {
  // p_w, R_wb, v_w of a known state: at (0 N, 90 E) n is x north = ECEF z, y east = -ECEF x,
  // z down = -ECEF y.
  NominalState x;
  x.nav.pos_llh_or_ned = Eigen::Vector3d(0.0, 90.0 * kDeg, 10.0);
  x.nav.v_n = Eigen::Vector3d(1.0, 2.0, 3.0);
  const ImuState s = ToImuState(Earth(false), x);
  EXPECT_TRUE(test::MatricesNear(s.p_w, Eigen::Vector3d(0.0, earth::wgs84::kA + 10.0, 0.0), 1e-6));
  EXPECT_TRUE(test::MatricesNear(s.v_w, Eigen::Vector3d(-2.0, -3.0, 1.0), 1e-12));
  Eigen::Matrix3d C_en;
  C_en << 0, -1, 0,  //
      0, 0, -1,      //
      1, 0, 0;
  EXPECT_TRUE(test::MatricesNear(s.q_wb.toRotationMatrix(), C_en, 1e-12));
}

TEST(StateAlgebra, JacobiansMatchCentralDifferencesOfTheExactMaps) {
  test::Random rnd(2);
  for (bool flat : {false, true}) {
    const EarthModel earth = Earth(flat);
    for (int i = 0; i < 10; ++i) {
      const NominalState x = SomeState(flat, &rnd);
      const Matrix15d J = TangentFromFilterJacobian(earth, x);
      const Matrix15d Jinv = FilterFromTangentJacobian(earth, x);
      // Steps of 1e-3 in every element (m, m/s, rad, ...): well inside the linear range, well
      // above the rounding of ECEF coordinates (1e-9 m at 6.4e6 m).
      const Eigen::MatrixXd Jn = test::NumericalJacobian(
          [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
            return FilterErrorToTangent(earth, x, d);
          },
          15, 1e-3);
      const Eigen::MatrixXd Jinv_n = test::NumericalJacobian(
          [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
            return TangentToFilterError(earth, x, d);
          },
          15, 1e-3);
      // Rows of positions difference ECEF coordinates (6.4e6 m, rounding 1e-9 m): over a 2e-3
      // step that is 5e-7. Every other row (the n-frame turn terms of 1e-7 among them) to 1e-9.
      const char* mode = flat ? "flat" : "wgs84";
      EXPECT_TRUE(test::MatricesNear(J.topRows<3>(), Jn.topRows<3>(), 2e-6)) << mode;
      EXPECT_TRUE(test::MatricesNear(J.bottomRows<12>(), Jn.bottomRows<12>(), 1e-9)) << mode;
      EXPECT_TRUE(test::MatricesNear(Jinv.topRows<3>(), Jinv_n.topRows<3>(), 2e-6)) << mode;
      EXPECT_TRUE(test::MatricesNear(Jinv.bottomRows<12>(), Jinv_n.bottomRows<12>(), 1e-9)) << mode;
      EXPECT_TRUE(test::MatricesNear(J * Jinv, Matrix15d::Identity(), 1e-12));
      // The n-frame turn terms are there in WGS-84 (of order 1/R), absent in flat Earth.
      const double turn = J.block<3, 3>(tangent::kAtt, kPos).cwiseAbs().maxCoeff();
      if (flat) {
        EXPECT_EQ(turn, 0.0);
      } else {
        EXPECT_GT(turn, 1e-8);
        EXPECT_LT(turn, 1e-5);
      }
    }
  }
}

// Sample covariance of the rows of X (zero mean assumed known: the samples are errors).
Matrix15d SampleCovariance(const std::vector<Vector15d>& X) {
  Matrix15d C = Matrix15d::Zero();
  for (const Vector15d& x : X) C += x * x.transpose();
  return C / static_cast<double>(X.size());
}

// Every element of the sample covariance S against the mapped one M: the difference within 5
// standard errors of a sample covariance, sqrt((M_ii M_jj + M_ij^2) / n) (normal samples).
::testing::AssertionResult CovariancesAgree(const Matrix15d& S, const Matrix15d& M, int n) {
  double worst = 0.0;
  int wi = 0, wj = 0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) {
      const double se = std::sqrt((M(i, i) * M(j, j) + M(i, j) * M(i, j)) / n);
      const double z = std::abs(S(i, j) - M(i, j)) / se;
      if (z > worst) worst = z, wi = i, wj = j;
    }
  if (worst < 5.0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "element (" << wi << ", " << wj << ") is " << worst << " standard errors off: sample "
         << S(wi, wj) << ", mapped " << M(wi, wj);
}

TEST(StateAlgebra, MappedCovariancesMatchMonteCarloAtTwentyDegreesOfYaw) {
  constexpr int kSamples = 20000;
  test::Random rnd(3);
  for (bool flat : {false, true}) {
    const EarthModel earth = Earth(flat);
    const NominalState x = SomeState(flat, &rnd);
    // Filter-convention sigmas: 20 m, 1 m/s, 2/2/20 deg, industrial-like biases; a correlation
    // between north position and yaw so the off-diagonal blocks are tested too.
    Vector15d sigma;
    sigma << 20, 20, 10, 1, 1, 0.5, 2 * kDeg, 2 * kDeg, 20 * kDeg, 5e-5, 5e-5, 5e-5, 1e-2, 1e-2,
        1e-2;
    Matrix15d L = sigma.asDiagonal();
    L(kAtt + 2, kPos) = 0.5 * sigma(kAtt + 2);  // yaw partly from north position
    const Matrix15d P = L * L.transpose();

    // Filter -> tangent: sample dx ~ N(0, P), map each exactly, compare with J P J^T.
    std::vector<Vector15d> samples;
    for (int k = 0; k < kSamples; ++k) {
      Vector15d z;
      for (int i = 0; i < 15; ++i) z(i) = rnd.Normal();
      samples.push_back(FilterErrorToTangent(earth, x, L * z));
    }
    const Matrix15d P_tangent = FilterCovarianceToTangent(earth, x, P);
    EXPECT_TRUE(CovariancesAgree(SampleCovariance(samples), P_tangent, kSamples))
        << (flat ? "flat" : "wgs84") << ", filter to tangent";

    // Tangent -> filter: sample in the tangent with the mapped covariance, map back, compare.
    const Eigen::LLT<Matrix15d> llt(P_tangent);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Matrix15d Lt = llt.matrixL();
    samples.clear();
    for (int k = 0; k < kSamples; ++k) {
      Vector15d z;
      for (int i = 0; i < 15; ++i) z(i) = rnd.Normal();
      samples.push_back(TangentToFilterError(earth, x, Lt * z));
    }
    const Matrix15d P_back = TangentCovarianceToFilter(earth, x, P_tangent);
    EXPECT_TRUE(test::MatricesNear(P_back, P, 1e-12, 1e-9));
    EXPECT_TRUE(CovariancesAgree(SampleCovariance(samples), P_back, kSamples))
        << (flat ? "flat" : "wgs84") << ", tangent to filter";
  }
}

TEST(StateAlgebra, ACovarianceMappedWithTheWrongSideOfTheAttitudeFailsTheCheck) {
  // The check above can fail: C_nb in place of C_bn (the other side of the perturbation) gives a
  // tangent covariance the samples reject.
  constexpr int kSamples = 20000;
  test::Random rnd(4);
  const EarthModel earth = Earth(false);
  const NominalState x = SomeState(false, &rnd);
  Vector15d sigma;
  sigma << 2, 2, 3, 0.1, 0.1, 0.1, 2 * kDeg, 2 * kDeg, 20 * kDeg, 5e-5, 5e-5, 5e-5, 1e-2, 1e-2,
      1e-2;
  const Matrix15d P = sigma.cwiseAbs2().asDiagonal();
  std::vector<Vector15d> samples;
  for (int k = 0; k < kSamples; ++k) {
    Vector15d z;
    for (int i = 0; i < 15; ++i) z(i) = rnd.Normal() * sigma(i);
    samples.push_back(FilterErrorToTangent(earth, x, z));
  }
  Matrix15d J = TangentFromFilterJacobian(earth, x);
  J.block<3, 3>(tangent::kAtt, kAtt) = x.nav.q_nb.toRotationMatrix();  // wrong: C_nb
  EXPECT_FALSE(CovariancesAgree(SampleCovariance(samples), J * P * J.transpose(), kSamples));
}

TEST(StateAlgebra, EstimateOutputHasTheCanonicalQuaternionSign) {
  const EarthModel earth = Earth(false);
  NominalState x;
  x.nav.pos_llh_or_ned = Eigen::Vector3d(0.5, 0.2, 3.0);
  x.nav.q_nb = Eigen::Quaterniond(-0.5, 0.5, -0.5, 0.5);
  const EstimateEpoch e = ToEstimate(earth, x, Matrix15d::Identity());
  EXPECT_GE(e.q_nb.w(), 0.0);
  EXPECT_NEAR(std::abs(e.q_nb.dot(x.nav.q_nb)), 1.0, 1e-15);
  EXPECT_TRUE(e.has_covariance);
  EXPECT_NEAR(e.pos.lat, 0.5, 1e-15);
}

}  // namespace
}  // namespace seanav
