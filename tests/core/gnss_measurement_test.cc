// The filter's analytic GNSS Jacobians against ceres::Jet derivatives of the one templated
// measurement model h(x), composed with the error-state retraction of docs/conventions.md
// (position displaced in the tangent plane at the estimate, C_nb = Exp(phi_n) C_nb_est, the n
// of the true state at the true position, biases added); and the noise a row's gyro rate brings
// into a velocity fix through the lever arm.
#include "seanav/core/gnss_measurement.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using J = ceres::Jet<double, 15>;
template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using M3 = Eigen::Matrix<T, 3, 3>;

struct Case {
  bool flat;
  NavState x;
  Eigen::Vector3d lever, w_ib_b;
};

// h(x (+) dx) in the world frame, with dx as Jets; returns antenna position and velocity in w.
void Predict(const EarthModel& earth, const Case& c, const Eigen::Matrix<J, 15, 1>& dx,
             V3<J>* p_ant, V3<J>* v_ant) {
  const WorldState w = ToWorld(earth, c.x);
  const V3<J> dp = dx.segment<3>(0), dv = dx.segment<3>(3), phi = dx.segment<3>(6),
              dbg = dx.segment<3>(9);
  const V3<J> p_w = w.p_w.cast<J>() + w.C_wn.cast<J>() * dp;
  M3<J> C_wn_true = w.C_wn.cast<J>();
  if (!earth.flat()) {
    const earth::GeodeticT<J> g = earth::EcefToGeodetic<J>(p_w);
    C_wn_true = earth::RotationEcefFromNed<J>(g.lat, g.lon);
  }
  const M3<J> R_wb = C_wn_true * so3::Exp(phi) * c.x.q_nb.toRotationMatrix().cast<J>();
  const V3<J> v_w = C_wn_true * (c.x.v_n.cast<J>() + dv);
  const V3<J> w_ie_w = earth.flat() ? V3<J>::Zero() : V3<J>(J(0), J(0), J(earth::wgs84::kOmegaIe));
  const V3<J> w_eb_b = c.w_ib_b.cast<J>() - dbg - R_wb.transpose() * w_ie_w;
  *p_ant = AntennaPosition<J>(p_w, R_wb, c.lever);
  *v_ant = AntennaVelocity<J>(v_w, R_wb, w_eb_b, c.lever);
}

std::vector<Case> Cases() {
  test::Random rnd(5);
  std::vector<Case> out;
  for (bool flat : {false, true}) {
    for (int i = 0; i < 5; ++i) {
      Case c;
      c.flat = flat;
      c.x.pos_llh_or_ned =
          flat ? Eigen::Vector3d(rnd.UniformVec3(-1000, 1000))
               : Eigen::Vector3d(rnd.Uniform(-1.2, 1.2), rnd.Uniform(-3, 3), rnd.Uniform(-10, 100));
      c.x.v_n = rnd.UniformVec3(-10, 10);
      c.x.q_nb = so3::ExpQuat(Eigen::Vector3d(rnd.UniformVec3(-3, 3)));
      c.lever = rnd.UniformVec3(-5, 5);
      c.w_ib_b = rnd.UniformVec3(-0.3, 0.3);
      out.push_back(c);
    }
  }
  return out;
}

TEST(GnssMeasurement, AnalyticJacobiansMatchJetDerivativesOfTheModel) {
  for (const Case& c : Cases()) {
    EarthModelOptions eo;
    eo.flat_earth = c.flat;
    eo.origin = {0.9, 0.2, 0.0};
    const EarthModel earth(eo);
    Eigen::Matrix<J, 15, 1> dx;
    for (int i = 0; i < 15; ++i) dx(i) = J(0.0, i);
    V3<J> p_ant, v_ant;
    Predict(earth, c, dx, &p_ant, &v_ant);
    // Measurements exactly at the prediction: y = 0, and dy/ddx = d(C_nw h)/ddx = H.
    Eigen::Vector3d p0;
    for (int r = 0; r < 3; ++r) p0(r) = p_ant(r).a;
    const earth::Geodetic z =
        c.flat ? earth.tangent_plane().FromNed(p0) : earth::EcefToGeodetic(p0);
    Eigen::Matrix3d C_aw = Eigen::Matrix3d::Identity();
    if (!c.flat) C_aw = earth::RotationEcefFromNed(z.lat, z.lon).transpose();
    Eigen::Matrix<double, 3, 15> Hp, Hv;
    Eigen::Vector3d v0;
    for (int r = 0; r < 3; ++r) {
      Hp.row(r) = p_ant(r).v.transpose();
      Hv.row(r) = v_ant(r).v.transpose();
      v0(r) = v_ant(r).a;
    }
    Hp = C_aw * Hp;
    Hv = C_aw * Hv;
    const GnssLinearization Lp = LinearizeGnssPosition(earth, c.x, c.lever, z);
    const GnssLinearization Lv = LinearizeGnssVelocity(earth, c.x, c.lever, c.w_ib_b, C_aw * v0);
    EXPECT_LT(Lp.y.norm(), 1e-8);
    EXPECT_LT(Lv.y.norm(), 1e-12);
    // The analytic H leaves out the turn of n with position: |l| / R < 1.4e-6 for position,
    // |v| / R < 2.7e-6 (per m of position error) for velocity, with |v| < 17 m/s here.
    EXPECT_TRUE(test::MatricesNear(Lp.H, Hp, 2e-6)) << (c.flat ? "flat" : "wgs84");
    EXPECT_TRUE(test::MatricesNear(Lv.H, Hv, 4e-6)) << (c.flat ? "flat" : "wgs84");
    if (c.flat) {  // no frame turn at all: exact
      EXPECT_TRUE(test::MatricesNear(Lp.H, Hp, 1e-12));
      EXPECT_TRUE(test::MatricesNear(Lv.H, Hv, 1e-12));
    }
  }
}

TEST(GnssMeasurement, InnovationIsLinearInTheError) {
  // y(z = h(x (+) dx)) ~ H dx to second order in dx.
  const Case c = Cases()[1];
  const EarthModel earth{EarthModelOptions{}};
  Eigen::Matrix<double, 15, 1> d;
  d << 0.3, -0.2, 0.5, 0.05, -0.02, 0.01, 2e-3, -1e-3, 3e-3, 1e-4, -2e-4, 3e-4, 0, 0, 0;
  Eigen::Matrix<J, 15, 1> dx;
  for (int i = 0; i < 15; ++i) dx(i) = J(d(i));
  V3<J> p_ant, v_ant;
  Predict(earth, c, dx, &p_ant, &v_ant);
  Eigen::Vector3d p;
  for (int r = 0; r < 3; ++r) p(r) = p_ant(r).a;
  const GnssLinearization L = LinearizeGnssPosition(earth, c.x, c.lever, earth::EcefToGeodetic(p));
  EXPECT_LT((L.y - L.H * d).norm(), 5 * d.segment<3>(6).squaredNorm() * c.lever.norm() + 1e-6);
}

// The noise a row's gyro rate brings into a velocity fix's prediction through the lever arm
// (InputNoiseCovariance) against the closed form C_nw R_wb [l x] Sigma [l x]^T R_wb^T C_nw^T
// (y = z - C_nw (v + R_wb (w x l)), d(w x l)/dw = -[l x]) and against the sample covariance of
// the innovation over 20000 draws of the rate's noise (1.4% sampling error per variance).
// Position fixes read no rate: zero, as for a lever arm of zero.
TEST(GnssMeasurement, RateNoiseThroughTheLeverArmHasItsCovariance) {
  const EarthModel earth{EarthModelOptions{}};
  const Case c = Cases()[1];
  const Eigen::Vector3d l(-2.0, 0.5, -8.0);
  NominalState x0;
  x0.nav = c.x;
  const ImuState s = ToImuState(earth, x0);
  MeasurementContext ctx = MakeContext(earth, s, c.w_ib_b);
  SetInputNoise(1.0 * M_PI / 180.0 / 60.0, 0.25 / 60.0, 0.01, &ctx);  // consumer, 100 Hz
  const double var = std::pow(1.0 * M_PI / 180.0 / 60.0, 2) / 0.01;
  ASSERT_NEAR(ctx.w_ib_b_cov(0, 0), var, 1e-18);
  const GnssVelocityModel vel(l);
  const Eigen::Vector3d z = ctx.C_nw * s.v_w + Eigen::Vector3d(0.01, -0.02, 0.03);
  const Eigen::MatrixXd S = InputNoiseCovariance(vel, s, ctx, z);
  const Eigen::Matrix3d A = ctx.C_nw * s.q_wb.toRotationMatrix() * so3::Hat(l);
  const Eigen::Matrix3d closed = A * ctx.w_ib_b_cov * A.transpose();
  EXPECT_TRUE(test::MatricesNear(S, closed, 1e-9 * closed.norm()));
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const int n = 20000;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    MeasurementContext noisy = ctx;
    noisy.w_ib_b += std::sqrt(var) * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d y = vel.Innovation(s, noisy, z, nullptr);
    mean += y / n;
    second += y * y.transpose() / n;
  }
  const Eigen::Matrix3d sample = second - mean * mean.transpose();
  std::printf("[figure] lever-arm rate noise, consumer at 8 m: sigma %.4f %.4f %.4f m/s\n",
              std::sqrt(S(0, 0)), std::sqrt(S(1, 1)), std::sqrt(S(2, 2)));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sample(i, i) / S(i, i), 1.0, 0.06) << "axis " << i;
  EXPECT_TRUE(InputNoiseCovariance(GnssPositionModel(l), s, ctx, z).isZero(0.0));
  EXPECT_TRUE(
      InputNoiseCovariance(GnssVelocityModel(Eigen::Vector3d::Zero()), s, ctx, z).isZero(0.0));
}

}  // namespace
}  // namespace seanav
