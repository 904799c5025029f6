// The generic MeasurementFactor: its Jacobians against Ceres' GradientChecker on our manifold for
// every built-in kind and a wrapped heading kind defined here; its residual against the
// dedicated GNSS factors (autodiffed by ceres::Jet) and against the filter's whitened
// innovation (analytic H), so one model serves the filter and the smoother.
#include "seanav/factors/measurement_factor.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "factor_test_util.h"
#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/factors/gnss_position_factor.h"
#include "seanav/factors/gnss_velocity_factor.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {
namespace {

using test_util::ProbeOk;
using test_util::StateBlocks;

// Heading (yaw of C_nb = C_nw R_wb), wrapped to (-pi, pi]: the kind needing a wrapper.
struct Heading : MeasurementFunctor<1> {
  template <typename T>
  Eigen::Matrix<T, 1, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    using std::atan2;
    const Eigen::Matrix<T, 3, 3> C_nb = c.C_nw.cast<T>() * x.R_wb;
    return Eigen::Matrix<T, 1, 1>(atan2(C_nb(1, 0), C_nb(0, 0)));
  }
  template <typename T>
  Eigen::Matrix<T, 1, 1> Innovation(const Eigen::Matrix<double, 1, 1>& z,
                                    const Eigen::Matrix<T, 1, 1>& h,
                                    const MeasurementContext&) const {
    T d = T(z(0)) - h(0);
    while (d > T(M_PI)) d -= T(2.0 * M_PI);
    while (d <= T(-M_PI)) d += T(2.0 * M_PI);
    return Eigen::Matrix<T, 1, 1>(d);
  }
};

EarthModel Earth(bool flat) {
  EarthModelOptions eo;
  eo.flat_earth = flat;
  eo.origin = earth::Geodetic{0.7, -0.2, 10.0};
  return EarthModel(eo);
}

ImuState RandomStateIn(bool flat, test::Random* rng) {
  ImuState s = test_util::RandomState(rng);
  if (flat) s.p_w = rng->UniformVec3(-2000, 2000);
  return s;
}

Eigen::MatrixXd RandomCovariance(int n, double scale, test::Random* rng) {
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = rng->Uniform(-1, 1);
  return scale * scale * (A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n));
}

Eigen::VectorXd Residual(const ceres::CostFunction& f, StateBlocks* b) {
  Eigen::VectorXd r(f.num_residuals());
  const std::vector<double*> p = b->Pointers();
  EXPECT_TRUE(f.Evaluate(p.data(), r.data(), nullptr));
  return r;
}

// The factor's Jacobian on the tangent (ambient blocks times the manifold's PlusJacobian), in
// the tangent order, n x 15.
Eigen::MatrixXd TangentJacobian(const ceres::CostFunction& f, StateBlocks* b) {
  const int n = f.num_residuals();
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMajor> J = {RowMajor(n, 3), RowMajor(n, 4), RowMajor(n, 3), RowMajor(n, 3),
                             RowMajor(n, 3)};
  std::vector<double*> jp;
  for (RowMajor& m : J) jp.push_back(m.data());
  Eigen::VectorXd r(n);
  const std::vector<double*> p = b->Pointers();
  EXPECT_TRUE(f.Evaluate(p.data(), r.data(), jp.data()));
  double plus[12];
  RightQuaternionManifold().PlusJacobian(b->q.data(), plus);
  const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> P(plus);
  Eigen::MatrixXd T(n, 15);
  T.middleCols(tangent::kPos, 3) = J[0];
  T.middleCols(tangent::kAtt, 3) = J[1] * P;
  T.middleCols(tangent::kVel, 3) = J[2];
  T.middleCols(tangent::kBg, 3) = J[3];
  T.middleCols(tangent::kBa, 3) = J[4];
  return T;
}

TEST(MeasurementFactor, JacobiansOfEveryKindMatchCentralDifferencesAndTheGradientChecker) {
  test::Random rng(51);
  RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds = {nullptr, &qm, nullptr, nullptr, nullptr};
  const AutoDiffMeasurementModel<Heading> heading("heading", {"heading_rad"});
  for (const bool flat : {false, true}) {
    const EarthModel earth = Earth(flat);
    for (int trial = 0; trial < 5; ++trial) {
      const ImuState x = RandomStateIn(flat, &rng);
      // Each kind with the parameters it takes: the GNSS kinds a lever arm, the non-holonomic
      // constraint the point it holds at, the others none.
      const auto params = [](const std::string& kind) -> MeasurementParams {
        if (kind == "gnss_position" || kind == "gnss_velocity")
          return {{"lever_arm_m", {1.0, -0.5, -4.0}}};
        if (kind == "nonholonomic") return {{"point_m", {-1.2, 0.3, 0.8}}};
        return {};
      };
      std::vector<std::unique_ptr<MeasurementModel>> models;
      for (const MeasurementKindInfo* k : MeasurementKinds())
        models.push_back(k->make(params(k->kind)));
      std::vector<const MeasurementModel*> all;
      for (const auto& m : models) all.push_back(m.get());
      all.push_back(&heading);
      const MeasurementContext c =
          MakeContext(earth, x, rng.UniformVec3(-0.3, 0.3), rng.UniformVec3(-1, 1));
      for (const MeasurementModel* model : all) {
        const std::string what = model->kind() + (flat ? " flat" : " wgs84");
        Measurement m;
        // A little off the prediction: z (-) h = 0.05 in every component.
        m.z = -model->Innovation(x, c, Eigen::VectorXd::Zero(model->dim()), nullptr);
        m.z += Eigen::VectorXd::Constant(model->dim(), 0.05);
        if (model->kind() == "gnss_position") m.z = x.p_w + rng.UniformVec3(-5, 5);
        m.R = RandomCovariance(model->dim(), 0.5, &rng);
        std::unique_ptr<ceres::CostFunction> f(MeasurementFactor::Create(model, m, c));
        StateBlocks b(x);
        // Central differences on the manifold (the shared helper), absolute and relative 1e-7:
        // the heading has structural zeros that a purely relative check cannot compare.
        // ECEF positions (6.4e6 m) round at 1e-9 m: for gnss_position in WGS-84 a step of 1e-3
        // keeps that rounding at 5e-7 and the truncation (lever arm turning, h^2 |l| / 6) near it.
        const bool ecef_position = model->kind() == "gnss_position" && !flat;
        const Eigen::MatrixXd Jn = test::NumericalJacobian(
            [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
              StateBlocks bd(TangentRetract(x, d));
              return Residual(*f, &bd);
            },
            15, ecef_position ? 1e-3 : 1e-6);
        const double tol = ecef_position ? 5e-6 : 1e-7;
        EXPECT_TRUE(test::MatricesNear(TangentJacobian(*f, &b), Jn, tol, tol)) << what;
        // Ceres' GradientChecker (Ridders in the ambient space, relative 1e-6) where no entry is
        // a structural zero computed in floating point: the heading's, the zero angular rate's
        // attitude Jacobian (the Earth rate turned, 7e-5 rad/s, whose near-zero entries are
        // rounding on both sides) and the non-holonomic one's (an entry zero in flat Earth that
        // rounds to 1e-16).
        if (model->kind() != "heading" && model->kind() != "zero_angular_rate" &&
            model->kind() != "nonholonomic") {
          const std::vector<double*> p = b.Pointers();
          ceres::GradientChecker checker(f.get(), &manifolds, ceres::NumericDiffOptions{});
          EXPECT_TRUE(ProbeOk(checker, p.data(), 1e-6)) << what;
        }
      }
    }
  }
}

TEST(MeasurementFactor, ResidualIsTheDedicatedGnssFactorsAndMinusTheFiltersWhitenedInnovation) {
  test::Random rng(52);
  for (const bool flat : {false, true}) {
    const EarthModel earth = Earth(flat);
    for (int trial = 0; trial < 10; ++trial) {
      const ImuState x = RandomStateIn(flat, &rng);
      const NominalState nominal = ToNominalState(earth, x, 0);
      const Eigen::Vector3d l_b = rng.UniformVec3(-3, 3);
      const Eigen::Vector3d sigma = rng.UniformVec3(0.3, 3.0);
      const Eigen::Matrix3d W = sigma.cwiseInverse().asDiagonal();
      const GnssPositionModel pos(l_b);
      const GnssVelocityModel vel(l_b);
      StateBlocks b(x);
      // The context at the fix (the dedicated factors take n there), raw rate, zero bias removed.
      const Eigen::Vector3d ant = AntennaPosition<double>(x.p_w, x.q_wb.toRotationMatrix(), l_b);
      const Eigen::Vector3d dz = rng.UniformVec3(-2, 2);
      ImuState at_fix = x;
      at_fix.p_w = ant + dz;
      const Eigen::Vector3d w_raw = rng.UniformVec3(-0.5, 0.5);
      const MeasurementContext c = MakeContext(earth, at_fix, w_raw);
      const earth::Geodetic z_g = flat ? earth.tangent_plane().FromNed(Eigen::Vector3d(ant + dz))
                                       : earth::EcefToGeodetic(Eigen::Vector3d(ant + dz));
      Measurement mp{0, GnssFixInWorld(earth, z_g),
                     Eigen::Matrix3d(sigma.cwiseAbs2().asDiagonal())};
      std::unique_ptr<ceres::CostFunction> generic(MeasurementFactor::Create(&pos, mp, c));
      std::unique_ptr<ceres::CostFunction> dedicated(
          flat ? GnssPositionFactor::CreateFlat(mp.z, sigma, l_b)
               : GnssPositionFactor::Create(z_g, sigma, l_b));
      Eigen::Vector3d rd;
      std::vector<double*> pp = {b.r.data(), b.q.data()};
      ASSERT_TRUE(dedicated->Evaluate(pp.data(), rd.data(), nullptr));
      const Eigen::VectorXd rg = Residual(*generic, &b);
      EXPECT_TRUE(test::MatricesNear(rg, rd, 1e-8)) << "position, flat " << flat;
      // The filter's analytic linearization takes NED at the predicted antenna: |dz| / R apart.
      Eigen::MatrixXd H;
      const Eigen::VectorXd yp = pos.FilterInnovation(earth, nominal, c, mp.z, &H);
      EXPECT_TRUE(test::MatricesNear(rg, -W * yp, 1e-5)) << "position, flat " << flat;

      // Velocity, with n at the predicted antenna, as the filter takes it.
      ImuState at_ant = x;
      at_ant.p_w = ant;
      const MeasurementContext cv = MakeContext(earth, at_ant, w_raw);
      const earth::Geodetic ant_g =
          flat ? earth.tangent_plane().FromNed(ant) : earth::EcefToGeodetic(ant);
      Measurement mv{0, rng.UniformVec3(-10, 10), Eigen::Matrix3d(sigma.cwiseAbs2().asDiagonal())};
      std::unique_ptr<ceres::CostFunction> gv(MeasurementFactor::Create(&vel, mv, cv));
      std::unique_ptr<ceres::CostFunction> dv(
          flat ? GnssVelocityFactor::CreateFlat(mv.z, sigma, w_raw, l_b)
               : GnssVelocityFactor::Create(ant_g, mv.z, sigma, w_raw, l_b));
      std::vector<double*> pv = {b.q.data(), b.v.data(), b.bg.data()};
      ASSERT_TRUE(dv->Evaluate(pv.data(), rd.data(), nullptr));
      const Eigen::VectorXd rgv = Residual(*gv, &b);
      EXPECT_TRUE(test::MatricesNear(rgv, rd, 1e-9)) << "velocity, flat " << flat;
      // The filter's view: the rate with its bias removed, as it propagated.
      MeasurementContext cf = cv;
      cf.w_ib_b = w_raw - x.bias.gyro;
      cf.bias_removed.gyro = x.bias.gyro;
      const Eigen::VectorXd yv = vel.FilterInnovation(earth, nominal, cf, mv.z, &H);
      EXPECT_TRUE(test::MatricesNear(rgv, -W * yv, 1e-8)) << "velocity, flat " << flat;
    }
  }
}

TEST(MeasurementFactor, AWrappedKindGivesTheShortWayRound) {
  // Heading measured at +179.9 deg, predicted at -179.9 deg: h (-) z is +0.2 deg, not -359.8.
  const AutoDiffMeasurementModel<Heading> heading("heading", {"heading_rad"});
  ImuState x;
  x.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(-179.9 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  const EarthModel flat = Earth(true);
  const MeasurementContext c = MakeContext(flat, x);
  Measurement m{0, Eigen::VectorXd::Constant(1, 179.9 * M_PI / 180),
                Eigen::MatrixXd::Identity(1, 1)};
  std::unique_ptr<ceres::CostFunction> f(MeasurementFactor::Create(&heading, m, c));
  StateBlocks b(x);
  EXPECT_NEAR(Residual(*f, &b)(0), 0.2 * M_PI / 180, 1e-12);
  // A covariance that is not positive definite, or of the wrong size, is refused.
  m.R(0, 0) = -1.0;
  EXPECT_THROW(MeasurementFactor::Create(&heading, m, c), std::invalid_argument);
  m.R = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(MeasurementFactor::Create(&heading, m, c), std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
