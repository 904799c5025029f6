// Preintegration with calibration states (PreintegrationOptions::calibration): at a zero
// calibration the deltas are the plain ones; the deltas' Jacobians in the biases and in every
// calibration element match central differences of re-integration at a non-zero calibration
// (where the rotation depends on b_a too, through S_g f); and the IMU residual's Jacobian in
// the calibration matches central differences of the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "seanav/core/preintegration.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using Eigen::Vector3d;
using test::MatricesNear;

const std::vector<std::string> kImuBlocks = {"gyro_scale", "accel_scale", "gyro_misalignment",
                                             "accel_misalignment", "gyro_g_sensitivity"};

// Rows of a turning, accelerating body (1 s at 100 Hz): rates and forces vary within the
// interval, so no column is proportional to another.
void Integrate(Preintegrator* pim) {
  const TimeNs dt = 10'000'000;
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    ImuIncrement inc;
    inc.dt = dt;
    inc.dtheta = Vector3d(0.3 * std::sin(2.0 * t), -0.2 + 0.25 * std::cos(3.0 * t), 0.5) * 0.01;
    inc.dv = Vector3d(1.5 * std::cos(t), -0.8 + 0.6 * std::sin(4.0 * t), -9.7 + 0.4 * t) * 0.01;
    pim->Integrate(inc);
  }
}

PreintegrationOptions Options(bool flat) {
  PreintegrationOptions o;
  o.earth.flat_earth = flat;
  o.calibration = StateLayout(kImuBlocks);
  o.gyro_bias_reintegration_threshold = std::numeric_limits<double>::infinity();
  o.accel_bias_reintegration_threshold = std::numeric_limits<double>::infinity();
  return o;
}

Eigen::VectorXd SomeCalibration(int m) {
  Eigen::VectorXd c(m);
  for (int i = 0; i < m; ++i) c(i) = 0.004 * std::cos(1.9 * i + 0.4);
  return c;
}

// [Log(dR0^T dR); dv - dv0; dp - dp0]: the deltas' change in their own tangent.
Eigen::Matrix<double, 9, 1> Change(const PreintegratedDeltas& a, const PreintegratedDeltas& b) {
  Eigen::Matrix<double, 9, 1> d;
  d << so3::Log(Eigen::Matrix3d(b.dR.transpose() * a.dR)), a.dv - b.dv, a.dp - b.dp;
  return d;
}

TEST(PreintegrationCalibration, AtZeroCalibrationTheDeltasAreThePlainOnes) {
  PreintegrationOptions plain = Options(false);
  plain.calibration = StateLayout();
  ImuBias b;
  b.gyro = Vector3d(1e-3, -2e-3, 5e-4);
  b.accel = Vector3d(0.02, -0.03, 0.05);
  Preintegrator p0(plain, b), p1(Options(false), b);
  Integrate(&p0);
  Integrate(&p1);
  const PreintegratedDeltas &d0 = p0.deltas(), &d1 = p1.deltas();
  EXPECT_TRUE(MatricesNear(d1.dR, d0.dR, 1e-15));
  EXPECT_TRUE(MatricesNear(d1.dv, d0.dv, 1e-14));
  EXPECT_TRUE(MatricesNear(d1.dp, d0.dp, 1e-14));
  EXPECT_TRUE(MatricesNear(d1.J_bias, d0.J_bias, 1e-14));
  EXPECT_TRUE(MatricesNear(p1.covariance(), p0.covariance(), 1e-18));
  EXPECT_EQ(d1.J_calibration.cols(), 27);
  EXPECT_EQ(d0.J_calibration.cols(), 0);
}

class PreintegrationCalibrationJacobians : public ::testing::TestWithParam<bool> {};

TEST_P(PreintegrationCalibrationJacobians, MatchCentralDifferencesOfReintegration) {
  const PreintegrationOptions o = Options(GetParam());
  const int m = o.calibration.dim() - 15;
  ImuBias b;
  b.gyro = Vector3d(1e-3, -2e-3, 5e-4);
  b.accel = Vector3d(0.02, -0.03, 0.05);
  const Eigen::VectorXd c = SomeCalibration(m);
  Preintegrator pim(o, b);
  pim.Reset(b, c);
  Integrate(&pim);
  const PreintegratedDeltas& d0 = pim.deltas();
  // Columns [b_g, b_a, calibration].
  Eigen::MatrixXd analytic(9, 6 + m);
  analytic << d0.J_bias, d0.J_calibration;
  Eigen::MatrixXd numeric(9, 6 + m);
  const double h = 1e-6;
  for (int j = 0; j < 6 + m; ++j) {
    auto at = [&](double s) {
      ImuBias bb = b;
      Eigen::VectorXd cc = c;
      if (j < 3)
        bb.gyro(j) += s;
      else if (j < 6)
        bb.accel(j - 3) += s;
      else
        cc(j - 6) += s;
      Preintegrator q(o, bb);
      q.Reset(bb, cc);
      Integrate(&q);
      return q.deltas();
    };
    numeric.col(j) = (Change(at(h), d0) - Change(at(-h), d0)) / (2.0 * h);
  }
  // The rotation's dependence on b_a through S_g: present, and matched.
  EXPECT_GT((analytic.block<3, 3>(0, 3).norm()), 1e-6);
  for (int j = 0; j < 6 + m; ++j)
    EXPECT_TRUE(
        MatricesNear(Eigen::MatrixXd(analytic.col(j)), Eigen::MatrixXd(numeric.col(j)), 1e-8, 1e-6))
        << "column " << j << "\nanalytic " << analytic.col(j).transpose() << "\nnumeric  "
        << numeric.col(j).transpose();
}

TEST_P(PreintegrationCalibrationJacobians, TheResidualsCalibrationJacobianMatchesDifferences) {
  const PreintegrationOptions o = Options(GetParam());
  const int m = o.calibration.dim() - 15;
  Preintegrator pim(o);
  pim.Reset(ImuBias{}, SomeCalibration(m));
  Integrate(&pim);
  ImuState si, sj;
  if (!GetParam()) si.p_w = Vector3d(4.0e6, 3.0e5, 4.9e6);
  si.q_wb = so3::ExpQuat(Vector3d(0.1, -0.2, 0.3));
  si.v_w = Vector3d(3.0, -1.0, 0.5);
  sj = PredictState(pim, si);
  sj.p_w += Vector3d(0.3, -0.2, 0.1);                  // away from a zero residual
  const Eigen::VectorXd c = SomeCalibration(m) * 1.3;  // away from the linearization point
  ImuResidualJacobians J;
  Eigen::Matrix<double, 15, Eigen::Dynamic> Jc;
  const Vector15d r0 = ImuResidual(pim, pim.deltas(), si, sj, c, &J, &Jc);
  const Eigen::MatrixXd N = test::NumericalJacobian(
      [&](const Eigen::VectorXd& d) {
        return Eigen::VectorXd(ImuResidual(pim, pim.deltas(), si, sj, c + d, nullptr, nullptr) -
                               r0);
      },
      m);
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(Jc), N, 1e-8, 1e-7));
  EXPECT_GT(Jc.norm(), 1e-3);
  // With the calibration at its linearization point the residual is the one without it.
  const Vector15d r1 = ImuResidual(pim, pim.deltas(), si, sj, nullptr);
  const Vector15d r2 =
      ImuResidual(pim, pim.deltas(), si, sj, pim.deltas().calibration, nullptr, nullptr);
  EXPECT_TRUE(MatricesNear(r1, r2, 0.0));
}
INSTANTIATE_TEST_SUITE_P(Preintegration, PreintegrationCalibrationJacobians,
                         ::testing::Values(false, true));

TEST(PreintegrationCalibration, ReintegratesBeyondTheThresholdsAndChecksSizes) {
  PreintegrationOptions o = Options(true);
  const int m = o.calibration.dim() - 15;
  o.calibration_reintegration_threshold = Eigen::VectorXd::Constant(m, 1e-3);
  Preintegrator pim(o);
  Integrate(&pim);
  bool re = true;
  pim.Linearization(ImuBias{}, Eigen::VectorXd::Constant(m, 5e-4), &re);
  EXPECT_FALSE(re);
  Eigen::VectorXd far = Eigen::VectorXd::Zero(m);
  far(4) = 2e-3;
  const PreintegratedDeltas d = pim.Linearization(ImuBias{}, far, &re);
  EXPECT_TRUE(re);
  EXPECT_EQ(d.calibration, far);
  EXPECT_THROW(pim.Linearization(ImuBias{}, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  o.calibration_reintegration_threshold = Eigen::VectorXd::Constant(3, 1e-3);
  EXPECT_NE(o.Validate(), "");
}

}  // namespace
}  // namespace seanav
