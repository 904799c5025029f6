// CalibratedMeasurementFactor: its Jacobians in the state and the calibration against central
// differences and Ceres' GradientChecker (with the Jacobian's row the prediction's own, so that
// the two must agree), and with every calibration term zero its residual is MeasurementFactor's.
#include "seanav/factors/calibrated_measurement_factor.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "factor_test_util.h"
#include "seanav/core/earth.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {
namespace {

using test_util::ProbeOk;
using test_util::StateBlocks;

const StateLayout& ImuLayout() {
  static const StateLayout l({"gyro_scale", "accel_scale", "gyro_misalignment",
                              "accel_misalignment", "gyro_g_sensitivity"});
  return l;
}

// Calibration terms at a consumer grade's size: scale 3e-3, misalignment 5e-3 rad, S_g 1e-4.
Eigen::VectorXd RandomCalibration(test::Random* rng) {
  const StateLayout& l = ImuLayout();
  Eigen::VectorXd c(l.dim() - kErrorStateDim);
  for (const StateBlock& b : l.blocks()) {
    if (b.offset < kErrorStateDim) continue;
    const double s = b.name == "gyro_g_sensitivity"              ? 1e-4
                     : b.name.find("scale") != std::string::npos ? 3e-3
                                                                 : 5e-3;
    for (int i = 0; i < b.size; ++i) c(b.offset - kErrorStateDim + i) = rng->Uniform(-s, s);
  }
  return c;
}

// The residual at the state's tangent d (15) and the calibration's change (the rest).
Eigen::VectorXd Residual(const ceres::CostFunction& f, const ImuState& x, const Eigen::VectorXd& c,
                         const Eigen::VectorXd& d) {
  StateBlocks b(TangentRetract(x, d.head<15>()));
  Eigen::VectorXd cd = c + d.tail(c.size());
  std::vector<double*> p = b.Pointers();
  p.push_back(cd.data());
  Eigen::VectorXd r(f.num_residuals());
  EXPECT_TRUE(f.Evaluate(p.data(), r.data(), nullptr));
  return r;
}

Eigen::MatrixXd AnalyticJacobian(const ceres::CostFunction& f, const ImuState& x,
                                 Eigen::VectorXd c) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int n = f.num_residuals();
  const int nc = static_cast<int>(c.size());
  std::vector<RowMajor> J = {RowMajor(n, 3), RowMajor(n, 4), RowMajor(n, 3),
                             RowMajor(n, 3), RowMajor(n, 3), RowMajor(n, nc)};
  std::vector<double*> jp;
  for (RowMajor& m : J) jp.push_back(m.data());
  StateBlocks b(x);
  std::vector<double*> p = b.Pointers();
  p.push_back(c.data());
  Eigen::VectorXd r(n);
  EXPECT_TRUE(f.Evaluate(p.data(), r.data(), jp.data()));
  double plus[12];
  RightQuaternionManifold().PlusJacobian(b.q.data(), plus);
  const Eigen::Map<const Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> P(plus);
  Eigen::MatrixXd T(n, 15 + nc);
  T.middleCols(tangent::kPos, 3) = J[0];
  T.middleCols(tangent::kAtt, 3) = J[1] * P;
  T.middleCols(tangent::kVel, 3) = J[2];
  T.middleCols(tangent::kBg, 3) = J[3];
  T.middleCols(tangent::kBa, 3) = J[4];
  T.rightCols(nc) = J[5];
  return T;
}

TEST(CalibratedMeasurementFactor, JacobiansMatchCentralDifferencesAndTheGradientChecker) {
  test::Random rng(61);
  RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds = {nullptr, &qm,     nullptr,
                                                         nullptr, nullptr, nullptr};
  EarthModelOptions eo;
  eo.origin = earth::Geodetic{0.7, -0.2, 10.0};
  const EarthModel earth(eo);
  // The kinds that read the rates: a GNSS velocity through an 8 m lever arm, the non-holonomic
  // constraint at a point 1.5 m away; and one that does not (its calibration columns must be
  // zero).
  for (const std::string kind : {"gnss_velocity", "nonholonomic", "gnss_position"}) {
    MeasurementParams params;
    if (kind == "nonholonomic") {
      params = {{"point_m", {-1.2, 0.3, 0.8}}};
    } else {
      params = {{"lever_arm_m", {1.0, -0.5, -8.0}}};
    }
    const std::unique_ptr<MeasurementModel> model = FindMeasurementKind(kind)->make(params);
    for (int trial = 0; trial < 4; ++trial) {
      const ImuState x = test_util::RandomState(&rng);
      const Eigen::VectorXd c = RandomCalibration(&rng);
      const Eigen::Vector3d w = rng.UniformVec3(-0.5, 0.5);
      const Eigen::Vector3d f = rng.UniformVec3(-2, 2) + Eigen::Vector3d(0, 0, -9.8);
      const MeasurementContext ctx = MakeContext(earth, x, w, f);
      Measurement m;
      m.z = -model->Innovation(x, ctx, Eigen::VectorXd::Zero(model->dim()), nullptr);
      m.z += Eigen::VectorXd::Constant(model->dim(), 0.05);
      m.R = 0.04 * Eigen::MatrixXd::Identity(model->dim(), model->dim());
      // The Jacobian's row the prediction's own: then it is the residual's exact derivative.
      std::unique_ptr<ceres::CostFunction> cf(
          CalibratedMeasurementFactor::Create(model.get(), m, ctx, ImuLayout(), w, f));
      const int nc = static_cast<int>(c.size());
      const Eigen::MatrixXd Jn =
          test::NumericalJacobian([&](const Eigen::VectorXd& d) { return Residual(*cf, x, c, d); },
                                  15 + nc, kind == "gnss_position" ? 1e-3 : 1e-6);
      const Eigen::MatrixXd Ja = AnalyticJacobian(*cf, x, c);
      const double tol = kind == "gnss_position" ? 5e-6 : 1e-7;
      EXPECT_TRUE(test::MatricesNear(Ja, Jn, tol, tol)) << kind << " trial " << trial;
      if (kind == "gnss_position") {
        EXPECT_EQ(Ja.rightCols(nc).norm(), 0.0);
      } else {
        EXPECT_GT(Ja.rightCols(nc).norm(), 0.1);  // the lever-arm rate's S_g, scale
      }
      if (kind == "gnss_velocity") {
        StateBlocks b(x);
        Eigen::VectorXd cc = c;
        std::vector<double*> p = b.Pointers();
        p.push_back(cc.data());
        ceres::GradientChecker checker(cf.get(), &manifolds, ceres::NumericDiffOptions{});
        EXPECT_TRUE(ProbeOk(checker, p.data(), 1e-6)) << kind << " trial " << trial;
      }
    }
  }
}

// With the lever arm and the time offset too (core/measurement_calibration.h): at a zero time
// offset estimate (where its first-order term leaves nothing out of the Jacobian) every column,
// the time offset's among them, against central differences; given mean rates, the regressors
// (the time offset's column, a rate-reading kind's lever arm columns) read them and nothing else
// changes.
TEST(CalibratedMeasurementFactor, LeverArmAndTimeOffsetColumnsMatchCentralDifferences) {
  test::Random rng(63);
  EarthModelOptions eo;
  eo.origin = earth::Geodetic{0.7, -0.2, 10.0};
  const EarthModel earth(eo);
  const StateLayout layout({"gyro_scale", "gyro_g_sensitivity", "lever_arm", "time_offset"});
  const int nc = layout.dim() - kErrorStateDim;
  const int lo = layout.Offset("lever_arm"), to = layout.Offset("time_offset");
  for (const std::string kind : {"gnss_velocity", "gnss_position"}) {
    const std::unique_ptr<MeasurementModel> model =
        FindMeasurementKind(kind)->make({{"lever_arm_m", {1.0, -0.5, -8.0}}});
    for (int trial = 0; trial < 3; ++trial) {
      const ImuState x = test_util::RandomState(&rng);
      Eigen::VectorXd c = Eigen::VectorXd::Zero(nc);
      c.head(3) = rng.UniformVec3(-3e-3, 3e-3);
      c.segment<3>(lo - kErrorStateDim) = rng.UniformVec3(-0.3, 0.3);
      const Eigen::Vector3d w = rng.UniformVec3(-0.5, 0.5);
      const Eigen::Vector3d f = rng.UniformVec3(-2, 2) + Eigen::Vector3d(0, 0, -9.8);
      const Eigen::Vector3d w_mean = w + rng.UniformVec3(-0.1, 0.1);
      const Eigen::Vector3d f_mean = f + rng.UniformVec3(-1, 1);
      const MeasurementContext ctx = MakeContext(earth, x, w, f);
      Measurement m;
      m.z = -model->Innovation(x, ctx, Eigen::VectorXd::Zero(3), nullptr) +
            Eigen::VectorXd::Constant(3, 0.05);
      m.R = 0.04 * Eigen::Matrix3d::Identity();
      // Without mean rates the regressors read the row's: the exact derivative.
      std::unique_ptr<ceres::CostFunction> cf(
          CalibratedMeasurementFactor::Create(model.get(), m, ctx, layout, w, f, true));
      const Eigen::MatrixXd Jn =
          test::NumericalJacobian([&](const Eigen::VectorXd& d) { return Residual(*cf, x, c, d); },
                                  15 + nc, kind == "gnss_position" ? 1e-3 : 1e-6);
      const Eigen::MatrixXd Ja = AnalyticJacobian(*cf, x, c);
      const double tol = kind == "gnss_position" ? 5e-6 : 1e-7;
      EXPECT_TRUE(test::MatricesNear(Ja, Jn, tol, tol)) << kind << " trial " << trial;
      const int ct = 15 + to - kErrorStateDim, cl = 15 + lo - kErrorStateDim;
      EXPECT_GT(Ja.col(ct).norm(), 0.1) << kind;
      EXPECT_GT(Ja.middleCols(cl, 3).norm(), 1.0) << kind;
      // With the mean rates: the time offset's column changes, and the lever arm's of a kind that
      // reads the rates (the velocity's w x l); nothing else, and not the residual.
      std::unique_ptr<ceres::CostFunction> mean(CalibratedMeasurementFactor::Create(
          model.get(), m, ctx, layout, w, f, true, &w_mean, &f_mean));
      const Eigen::MatrixXd Jm = AnalyticJacobian(*mean, x, c);
      EXPECT_GT((Jm.col(ct) - Ja.col(ct)).norm(), 1e-3) << kind;
      EXPECT_EQ(Jm.leftCols(cl), Ja.leftCols(cl));
      if (kind == "gnss_position") {
        EXPECT_EQ(Jm.middleCols(cl, 3), Ja.middleCols(cl, 3));
      } else {
        EXPECT_GT((Jm.middleCols(cl, 3) - Ja.middleCols(cl, 3)).norm(), 1e-3);
      }
      EXPECT_EQ(Residual(*mean, x, c, Eigen::VectorXd::Zero(15 + nc)),
                Residual(*cf, x, c, Eigen::VectorXd::Zero(15 + nc)));
      // Off the sensor's clock (an aiding row) the time offset's column is zero.
      std::unique_ptr<ceres::CostFunction> off(
          CalibratedMeasurementFactor::Create(model.get(), m, ctx, layout, w, f, false));
      EXPECT_EQ(AnalyticJacobian(*off, x, c).col(15 + to - kErrorStateDim).norm(), 0.0);
    }
  }
}

TEST(CalibratedMeasurementFactor, WithZeroTermsIsTheMeasurementFactor) {
  test::Random rng(62);
  EarthModelOptions eo;
  eo.flat_earth = true;
  const EarthModel earth(eo);
  const std::unique_ptr<MeasurementModel> model =
      FindMeasurementKind("gnss_velocity")->make({{"lever_arm_m", {2.0, 0.5, -6.0}}});
  for (int trial = 0; trial < 5; ++trial) {
    ImuState x = test_util::RandomState(&rng);
    x.p_w = rng.UniformVec3(-1000, 1000);
    const Eigen::Vector3d w = rng.UniformVec3(-0.5, 0.5), f = rng.UniformVec3(-3, 3);
    const MeasurementContext ctx = MakeContext(earth, x, w, f);
    Measurement m;
    m.z = rng.UniformVec3(-5, 5);
    m.R = 0.01 * Eigen::Matrix3d::Identity();
    std::unique_ptr<ceres::CostFunction> plain(MeasurementFactor::Create(model.get(), m, ctx));
    std::unique_ptr<ceres::CostFunction> cal(CalibratedMeasurementFactor::Create(
        model.get(), m, ctx, ImuLayout(), rng.UniformVec3(-1, 1), rng.UniformVec3(-1, 1)));
    StateBlocks b(x);
    std::vector<double*> p = b.Pointers();
    Eigen::Vector3d r0, r1;
    ASSERT_TRUE(plain->Evaluate(p.data(), r0.data(), nullptr));
    Eigen::VectorXd c = Eigen::VectorXd::Zero(ImuLayout().dim() - kErrorStateDim);
    p.push_back(c.data());
    ASSERT_TRUE(cal->Evaluate(p.data(), r1.data(), nullptr));
    EXPECT_EQ(r0, r1);  // the zero correction is the bias subtraction, bit for bit
  }
}

TEST(CalibratedMeasurementFactor, RefusesALayoutWithoutCalibration) {
  const std::unique_ptr<MeasurementModel> model =
      FindMeasurementKind("gnss_velocity")->make({{"lever_arm_m", {0.0, 0.0, 0.0}}});
  Measurement m;
  m.z = Eigen::Vector3d::Zero();
  m.R = Eigen::Matrix3d::Identity();
  EXPECT_THROW(
      CalibratedMeasurementFactor::Create(model.get(), m, {}, StateLayout(),
                                          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
      std::invalid_argument);
}

}  // namespace
}  // namespace seanav::factors
