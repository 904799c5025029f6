// GnssPositionFactor and GnssVelocityFactor: GradientChecker with our manifold (ECEF and flat
// NED), zero at a state that produces the fix (core templates and plain Eigen), whitening by
// sigmas and by full covariances, a small solve, and the residual against the filter's
// innovation for the same state.
#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "factor_test_util.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/factors/gnss_position_factor.h"
#include "seanav/factors/gnss_velocity_factor.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {
namespace {

using test_util::StateBlocks;

const Eigen::Vector3d kWie(0.0, 0.0, earth::wgs84::kOmegaIe);

// A flat-plane state: p_n within 2 km of the origin, q_nb, v_n, b_g (same blocks as ECEF).
ImuState RandomFlatState(test::Random* rng) {
  ImuState s = test_util::RandomState(rng);
  s.p_w = rng->UniformVec3(-2000, 2000);
  return s;
}

Eigen::Vector3d RandomSigma(test::Random* rng) { return rng->UniformVec3(0.3, 3.0); }

Eigen::Vector3d Eval(const ceres::CostFunction& f, std::vector<double*> p) {
  Eigen::Vector3d r;
  EXPECT_TRUE(f.Evaluate(p.data(), r.data(), nullptr));
  return r;
}

std::vector<double*> PosBlocks(StateBlocks* b) { return {b->r.data(), b->q.data()}; }
std::vector<double*> VelBlocks(StateBlocks* b) { return {b->q.data(), b->v.data(), b->bg.data()}; }

// Plain-Eigen truth of a state's antenna (not through core's templates): the lever arm rotated
// into w, and the antenna velocity as v + (R w_eb_b) x (R l_b).
Eigen::Vector3d PlainAntenna(const ImuState& s, const Eigen::Vector3d& l_b) {
  return s.p_w + s.q_wb._transformVector(l_b);
}
Eigen::Vector3d PlainAntennaVelocity(const ImuState& s, const Eigen::Vector3d& w_eb_b,
                                     const Eigen::Vector3d& l_b) {
  return s.v_w + (s.q_wb * w_eb_b).cross(s.q_wb * l_b);
}

TEST(GnssFactors, GradientChecker) {
  test::Random rng(31);
  RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> pos_m = {nullptr, &qm};
  const std::vector<const ceres::Manifold*> vel_m = {&qm, nullptr, nullptr};
  for (const bool flat : {false, true}) {
    for (int trial = 0; trial < 10; ++trial) {
      const ImuState x = flat ? RandomFlatState(&rng) : test_util::RandomState(&rng);
      const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3);
      const Eigen::Vector3d zp = x.p_w + rng.UniformVec3(-10, 10);
      const Eigen::Vector3d zv = rng.UniformVec3(-10, 10), w_ib = rng.UniformVec3(-0.5, 0.5);
      std::unique_ptr<ceres::CostFunction> fp(
          flat ? GnssPositionFactor::CreateFlat(zp, RandomSigma(&rng), l_b)
               : GnssPositionFactor::CreateEcef(zp, RandomSigma(&rng), l_b));
      std::unique_ptr<ceres::CostFunction> fv(
          flat ? GnssVelocityFactor::CreateFlat(zv, RandomSigma(&rng), w_ib, l_b)
               : GnssVelocityFactor::Create(earth::EcefToGeodetic(zp), zv, RandomSigma(&rng), w_ib,
                                            l_b));
      StateBlocks b(x);
      std::vector<double*> pp = PosBlocks(&b), pv = VelBlocks(&b);
      ceres::GradientChecker cp(fp.get(), &pos_m, ceres::NumericDiffOptions{});
      ceres::GradientChecker cv(fv.get(), &vel_m, ceres::NumericDiffOptions{});
      EXPECT_TRUE(test_util::ProbeOk(cp, pp.data(), 1e-6)) << "position, flat " << flat;
      EXPECT_TRUE(test_util::ProbeOk(cv, pv.data(), 1e-6)) << "velocity, flat " << flat;
    }
  }
}

TEST(GnssFactors, ZeroAtTheStateThatProducesTheFix) {
  test::Random rng(32);
  for (const bool flat : {false, true}) {
    for (int trial = 0; trial < 10; ++trial) {
      const ImuState x = flat ? RandomFlatState(&rng) : test_util::RandomState(&rng);
      const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3), sigma = RandomSigma(&rng);
      const Eigen::Matrix3d R = x.q_wb.toRotationMatrix();
      // The fix from core's template and from plain Eigen: the same point.
      const Eigen::Vector3d ant = AntennaPosition<double>(x.p_w, R, l_b);
      ASSERT_LT((ant - PlainAntenna(x, l_b)).norm(), 1e-8);
      // Velocity: choose the body rate w.r.t. Earth, build the raw gyro rate from it.
      const Eigen::Vector3d w_eb_b = rng.UniformVec3(-0.5, 0.5);
      const Eigen::Vector3d w_ib_b =
          w_eb_b + x.bias.gyro +
          (flat ? Eigen::Vector3d::Zero() : Eigen::Vector3d(R.transpose() * kWie));
      const Eigen::Vector3d v_ant = AntennaVelocity<double>(x.v_w, R, w_eb_b, l_b);
      ASSERT_LT((v_ant - PlainAntennaVelocity(x, w_eb_b, l_b)).norm(), 1e-10);
      StateBlocks b(x);
      if (flat) {
        std::unique_ptr<ceres::CostFunction> fp(
            GnssPositionFactor::CreateFlat(PlainAntenna(x, l_b), sigma, l_b));
        std::unique_ptr<ceres::CostFunction> fv(
            GnssVelocityFactor::CreateFlat(v_ant, sigma, w_ib_b, l_b));
        EXPECT_LT(Eval(*fp, PosBlocks(&b)).norm(), 1e-9);
        EXPECT_LT(Eval(*fv, VelBlocks(&b)).norm(), 1e-12);
      } else {
        const earth::Geodetic g = earth::EcefToGeodetic(ant);
        const Eigen::Vector3d v_n = earth::RotationEcefFromNed(g.lat, g.lon).transpose() *
                                    PlainAntennaVelocity(x, w_eb_b, l_b);
        std::unique_ptr<ceres::CostFunction> fg(GnssPositionFactor::Create(g, sigma, l_b));
        std::unique_ptr<ceres::CostFunction> fe(
            GnssPositionFactor::CreateEcef(PlainAntenna(x, l_b), sigma, l_b));
        std::unique_ptr<ceres::CostFunction> fv(
            GnssVelocityFactor::Create(g, v_n, sigma, w_ib_b, l_b));
        EXPECT_LT(Eval(*fg, PosBlocks(&b)).norm(), 1e-6);  // geodetic round trip (~1e-9 m)
        EXPECT_LT(Eval(*fe, PosBlocks(&b)).norm(), 1e-6);
        EXPECT_LT(Eval(*fv, VelBlocks(&b)).norm(), 1e-9);
      }
    }
  }
}

TEST(GnssFactors, WhitenedResidualIsTheNedErrorOverSigma) {
  test::Random rng(33);
  for (const bool flat : {false, true}) {
    const ImuState truth = flat ? RandomFlatState(&rng) : test_util::RandomState(&rng);
    const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3), sigma = RandomSigma(&rng);
    const Eigen::Vector3d z = PlainAntenna(truth, l_b);
    const earth::Geodetic g = earth::EcefToGeodetic(z);
    const Eigen::Matrix3d C_wn =
        flat ? Eigen::Matrix3d::Identity() : earth::RotationEcefFromNed(g.lat, g.lon);
    // Move the state by dn (m, NED at the fix): prediction minus measurement = dn / sigma.
    const Eigen::Vector3d dn(1.5, -2.0, 0.7);
    ImuState x = truth;
    x.p_w += C_wn * dn;
    StateBlocks b(x);
    for (const double k : {1.0, 2.0, 10.0}) {
      std::unique_ptr<ceres::CostFunction> f(flat
                                                 ? GnssPositionFactor::CreateFlat(z, k * sigma, l_b)
                                                 : GnssPositionFactor::Create(g, k * sigma, l_b));
      EXPECT_TRUE(test::MatricesNear(Eval(*f, PosBlocks(&b)), dn.cwiseQuotient(k * sigma), 1e-6));
    }
    // Velocity: a state faster by dv (NED) gives dv / sigma, and 1/k of it at k sigma.
    const Eigen::Vector3d w_ib = rng.UniformVec3(-0.3, 0.3);
    const Eigen::Vector3d dv(0.2, 0.1, -0.3);
    std::unique_ptr<ceres::CostFunction> f0(
        flat ? GnssVelocityFactor::CreateFlat(Eigen::Vector3d::Zero(), sigma, w_ib, l_b)
             : GnssVelocityFactor::Create(g, Eigen::Vector3d::Zero(), sigma, w_ib, l_b));
    StateBlocks b0(truth);
    const Eigen::Vector3d r0 = Eval(*f0, VelBlocks(&b0));
    ImuState xv = truth;
    xv.v_w += C_wn * dv;
    StateBlocks bv(xv);
    EXPECT_TRUE(test::MatricesNear(Eval(*f0, VelBlocks(&bv)) - r0, dv.cwiseQuotient(sigma), 1e-12));
    std::unique_ptr<ceres::CostFunction> f10(
        flat ? GnssVelocityFactor::CreateFlat(Eigen::Vector3d::Zero(), 10 * sigma, w_ib, l_b)
             : GnssVelocityFactor::Create(g, Eigen::Vector3d::Zero(), 10 * sigma, w_ib, l_b));
    EXPECT_TRUE(
        test::MatricesNear(Eval(*f10, VelBlocks(&bv)), Eval(*f0, VelBlocks(&bv)) / 10.0, 1e-12));
  }
  EXPECT_THROW(GnssPositionFactor::CreateFlat(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1),
                                              Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(GnssVelocityFactor::CreateFlat(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, -1, 1),
                                              Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

TEST(GnssFactors, FullCovarianceWhitensByItsInverse) {
  // With R = full NED covariance: |r|^2 = e^T R^-1 e (R^-1 by Eigen's inverse, not the factor's
  // Cholesky), and a diagonal R gives the sigma factor's residual.
  test::Random rng(34);
  for (const bool flat : {false, true}) {
    const ImuState truth = flat ? RandomFlatState(&rng) : test_util::RandomState(&rng);
    const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3), sigma = RandomSigma(&rng);
    const Eigen::Vector3d z = PlainAntenna(truth, l_b);
    const earth::Geodetic g = earth::EcefToGeodetic(z);
    const Eigen::Matrix3d C_wn =
        flat ? Eigen::Matrix3d::Identity() : earth::RotationEcefFromNed(g.lat, g.lon);
    Eigen::Matrix3d corr;
    corr << 1.0, 0.6, -0.3, 0.6, 1.0, 0.2, -0.3, 0.2, 1.0;
    const Eigen::Matrix3d R = sigma.asDiagonal() * corr * sigma.asDiagonal();
    const Eigen::Matrix3d R_diag = sigma.cwiseAbs2().asDiagonal();
    const Eigen::Vector3d dn(1.5, -2.0, 0.7), dv(0.2, 0.1, -0.3);
    ImuState x = truth;
    x.p_w += C_wn * dn;
    x.v_w += C_wn * dv;
    StateBlocks b(x), b0(truth);
    std::unique_ptr<ceres::CostFunction> fp(
        flat ? GnssPositionFactor::CreateFlatFromCovariance(z, R, l_b)
             : GnssPositionFactor::CreateFromCovariance(g, R, l_b));
    std::unique_ptr<ceres::CostFunction> fd(
        flat ? GnssPositionFactor::CreateFlatFromCovariance(z, R_diag, l_b)
             : GnssPositionFactor::CreateFromCovariance(g, R_diag, l_b));
    std::unique_ptr<ceres::CostFunction> fs(flat ? GnssPositionFactor::CreateFlat(z, sigma, l_b)
                                                 : GnssPositionFactor::Create(g, sigma, l_b));
    const double chi2 = dn.dot(R.inverse() * dn);
    EXPECT_NEAR(Eval(*fp, PosBlocks(&b)).squaredNorm(), chi2, 1e-6 * chi2);
    EXPECT_GT(std::abs(chi2 - dn.dot(R_diag.inverse() * dn)), 0.1);  // the correlations matter
    EXPECT_TRUE(test::MatricesNear(Eval(*fd, PosBlocks(&b)), Eval(*fs, PosBlocks(&b)), 1e-9));
    // Velocity: the residual's change from the truth is linear in dv.
    const Eigen::Vector3d w_ib = rng.UniformVec3(-0.3, 0.3);
    std::unique_ptr<ceres::CostFunction> fv(
        flat ? GnssVelocityFactor::CreateFlatFromCovariance(Eigen::Vector3d::Zero(), R, w_ib, l_b)
             : GnssVelocityFactor::CreateFromCovariance(g, Eigen::Vector3d::Zero(), R, w_ib, l_b));
    std::unique_ptr<ceres::CostFunction> fvs(
        flat ? GnssVelocityFactor::CreateFlat(Eigen::Vector3d::Zero(), sigma, w_ib, l_b)
             : GnssVelocityFactor::Create(g, Eigen::Vector3d::Zero(), sigma, w_ib, l_b));
    const Eigen::Vector3d rv = Eval(*fv, VelBlocks(&b)) - Eval(*fv, VelBlocks(&b0));
    const double chi2v = dv.dot(R.inverse() * dv);
    EXPECT_NEAR(rv.squaredNorm(), chi2v, 1e-9 * chi2v);
    EXPECT_GT((rv - (Eval(*fvs, VelBlocks(&b)) - Eval(*fvs, VelBlocks(&b0)))).norm(), 0.01);
  }
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 1) = bad(1, 0) = 1.5;  // not positive definite
  EXPECT_THROW(GnssPositionFactor::CreateFlatFromCovariance(Eigen::Vector3d::Zero(), bad,
                                                            Eigen::Vector3d::Zero()),
               std::invalid_argument);
  bad(0, 1) = 0.1;  // not symmetric
  EXPECT_THROW(GnssVelocityFactor::CreateFlatFromCovariance(
                   Eigen::Vector3d::Zero(), bad, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

TEST(GnssFactors, SolvesThePositionFromThreeAttitudes) {
  test::Random rng(34);
  const ImuState truth = test_util::RandomState(&rng);
  const Eigen::Vector3d l_b(1.2, -0.4, -2.5);
  std::array<double, 3> r;
  Eigen::Map<Eigen::Vector3d>(r.data()) = truth.p_w + Eigen::Vector3d(30, -20, 50);
  std::array<std::array<double, 4>, 3> q;
  RightQuaternionManifold qm;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (int k = 0; k < 3; ++k) {
    ImuState s = truth;
    s.q_wb = so3::ExpQuat(Eigen::Vector3d(rng.Uniform(0, 3.0) * rng.UnitVec3()));
    Eigen::Map<Eigen::Vector4d>(q[k].data()) = s.q_wb.coeffs();
    const earth::Geodetic z = earth::EcefToGeodetic(PlainAntenna(s, l_b));
    problem.AddResidualBlock(GnssPositionFactor::Create(z, Eigen::Vector3d(0.5, 0.5, 1.0), l_b),
                             nullptr, r.data(), q[k].data());
    problem.SetManifold(q[k].data(), &qm);
    problem.SetParameterBlockConstant(q[k].data());
  }
  ceres::Solver::Options options;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(r.data()) - truth.p_w).norm(), 1e-6)
      << summary.BriefReport();
  EXPECT_LT(summary.final_cost, 1e-12);
}

// The ECEF state as the filter's NavState: lat, lon, h, v_n = C_ne v_e, q_nb = C_ne q_eb.
NavState ToNavState(const ImuState& s, bool flat) {
  NavState n;
  if (flat) {
    n.pos_llh_or_ned = s.p_w;
    n.v_n = s.v_w;
    n.q_nb = s.q_wb;
    return n;
  }
  const earth::Geodetic g = earth::EcefToGeodetic(s.p_w);
  const Eigen::Matrix3d C_ne = earth::RotationEcefFromNed(g.lat, g.lon).transpose();
  n.pos_llh_or_ned = Eigen::Vector3d(g.lat, g.lon, g.h);
  n.v_n = C_ne * s.v_w;
  n.q_nb = Eigen::Quaterniond(C_ne) * s.q_wb;
  return n;
}

TEST(GnssFactors, ResidualIsMinusTheFiltersWhitenedInnovation) {
  test::Random rng(35);
  for (const bool flat : {false, true}) {
    EarthModelOptions eo;
    eo.flat_earth = flat;
    eo.origin = earth::Geodetic{0.7, -0.2, 10.0};
    const EarthModel model(eo);
    for (int trial = 0; trial < 10; ++trial) {
      const ImuState x = flat ? RandomFlatState(&rng) : test_util::RandomState(&rng);
      const NavState nav = ToNavState(x, flat);
      const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3), sigma = RandomSigma(&rng);
      const Eigen::Matrix3d S = sigma.cwiseInverse().asDiagonal();
      StateBlocks b(x);
      // Position: a fix a few metres from the predicted antenna.
      const Eigen::Vector3d ant = PlainAntenna(x, l_b);
      const earth::Geodetic ant_g =
          flat ? model.tangent_plane().FromNed(ant) : earth::EcefToGeodetic(ant);
      const Eigen::Vector3d dz = rng.UniformVec3(-2, 2);
      const earth::Geodetic z =
          flat ? model.tangent_plane().FromNed(ant + dz)
               : earth::EcefToGeodetic(
                     Eigen::Vector3d(ant + earth::RotationEcefFromNed(ant_g.lat, ant_g.lon) * dz));
      std::unique_ptr<ceres::CostFunction> fp(
          flat ? GnssPositionFactor::CreateFlat(ant + dz, sigma, l_b)
               : GnssPositionFactor::Create(z, sigma, l_b));
      const GnssLinearization Lp = LinearizeGnssPosition(model, nav, l_b, z);
      // NED at the fix vs at the predicted antenna: the frames differ by |dz| / R rad, so the
      // residuals by |dz|^2 / (R sigma) < 12 / 6.4e6 / 0.3 = 6e-6.
      EXPECT_TRUE(test::MatricesNear(Eval(*fp, PosBlocks(&b)), -S * Lp.y, 1e-5)) << "flat " << flat;
      EXPECT_GT(Lp.y.norm(), 0.1);
      // Velocity: the filter takes the bias-corrected rate, the factor the raw one and b_g.
      const Eigen::Vector3d w_ib_raw = rng.UniformVec3(-0.5, 0.5);
      const Eigen::Vector3d z_v = rng.UniformVec3(-10, 10);
      std::unique_ptr<ceres::CostFunction> fv(
          flat ? GnssVelocityFactor::CreateFlat(z_v, sigma, w_ib_raw, l_b)
               : GnssVelocityFactor::Create(ant_g, z_v, sigma, w_ib_raw, l_b));
      const GnssLinearization Lv =
          LinearizeGnssVelocity(model, nav, l_b, w_ib_raw - x.bias.gyro, z_v);
      EXPECT_TRUE(test::MatricesNear(Eval(*fv, VelBlocks(&b)), -S * Lv.y, 1e-8)) << "flat " << flat;
      EXPECT_GT(Lv.y.norm(), 0.1);
    }
  }
}

}  // namespace
}  // namespace seanav::factors
