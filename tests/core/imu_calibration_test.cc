// The IMU calibration model (core/imu_calibration.h): the correction inverts the forward model
// written out here from the paper's form, zero terms change nothing bit for bit, and the
// first-order Jacobian matches central differences of the correction in every column.
#include "seanav/core/imu_calibration.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "seanav/core/error_state.h"

namespace seanav {
namespace {

const std::vector<std::string> kImuBlocks = {"gyro_scale", "accel_scale", "gyro_misalignment",
                                             "accel_misalignment", "gyro_g_sensitivity"};

// A calibration with every IMU term well away from zero (a consumer IMU's size, 10x for some).
Eigen::VectorXd SomeCalibration(const StateLayout& layout) {
  Eigen::VectorXd c(layout.dim() - kErrorStateDim);
  for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = 0.01 * std::sin(1.7 * double(i) + 0.3);
  const int s = layout.Offset("gyro_g_sensitivity") - kErrorStateDim;
  c.segment(s, 9) *= 0.1;  // (rad/s)/(m/s^2)
  return c;
}

TEST(ImuCalibration, TheCorrectionInvertsTheSensorModel) {
  const StateLayout layout(kImuBlocks);
  const ImuCalibration c = ImuCalibrationFrom(layout, SomeCalibration(layout));
  ImuBias b;
  b.gyro = Eigen::Vector3d(0.01, -0.02, 0.005);
  b.accel = Eigen::Vector3d(0.1, 0.2, -0.3);
  const Eigen::Vector3d w(0.3, -0.1, 0.7), f(1.2, -0.4, -9.6);
  // The forward model, written from the paper's form (f_meas = (1 + dK)(f + N f + b), w_meas =
  // (1 + dK)(w + N w + S f + b)), element by element.
  Eigen::Vector3d f_meas, w_meas;
  for (int i = 0; i < 3; ++i) {
    double fi = f(i) + b.accel(i), wi = w(i) + b.gyro(i);
    for (int j = 0; j < 3; ++j) {
      fi += c.accel_misalignment(i, j) * f(j);
      wi += c.gyro_misalignment(i, j) * w(j) + c.gyro_g_sensitivity(i, j) * f(j);
    }
    f_meas(i) = (1.0 + c.accel_scale(i)) * fi;
    w_meas(i) = (1.0 + c.gyro_scale(i)) * wi;
  }
  const double dt = 0.01;
  Eigen::Vector3d dtheta_c, dv_c;
  CorrectImuIncrement(c, b, dt, w_meas * dt, f_meas * dt, &dtheta_c, &dv_c);
  EXPECT_LT((dv_c / dt - f).norm(), 1e-13);
  EXPECT_LT((dtheta_c / dt - w).norm(), 1e-13);
  EXPECT_EQ(c.gyro_misalignment.diagonal(), Eigen::Vector3d::Zero());
}

TEST(ImuCalibration, ZeroTermsSubtractTheBiasAloneBitForBit) {
  const StateLayout layout(kImuBlocks);
  const ImuCalibration c = ImuCalibrationFrom(layout, Eigen::VectorXd::Zero(layout.dim() - 15));
  ImuBias b;
  b.gyro = Eigen::Vector3d(0.0123, -0.0456, 0.00789);
  b.accel = Eigen::Vector3d(0.1234, 0.2345, -0.3456);
  const double dt = 0.00999;
  const Eigen::Vector3d dtheta(0.0031, -0.0017, 0.0071), dv(0.0121, -0.0043, -0.0961);
  Eigen::Vector3d dtheta_c, dv_c;
  CorrectImuIncrement(c, b, dt, dtheta, dv, &dtheta_c, &dv_c);
  const Eigen::Vector3d gyro = dtheta - b.gyro * dt, accel = dv - b.accel * dt;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(dtheta_c(i), gyro(i));
    EXPECT_EQ(dv_c(i), accel(i));
  }
}

TEST(ImuCalibration, TheJacobianMatchesCentralDifferences) {
  const StateLayout layout(kImuBlocks);
  const Eigen::VectorXd cal = SomeCalibration(layout);
  ImuBias b;
  b.gyro = Eigen::Vector3d(0.01, -0.02, 0.005);
  b.accel = Eigen::Vector3d(0.1, 0.2, -0.3);
  const double dt = 0.01;
  const Eigen::Vector3d dtheta = Eigen::Vector3d(0.3, -0.1, 0.7) * dt;
  const Eigen::Vector3d dv = Eigen::Vector3d(1.2, -0.4, -9.6) * dt;
  // The corrected increments as a function of the whole state's error (navigation columns have
  // no effect on them).
  const auto correct = [&](const Eigen::VectorXd& dx) {
    ImuBias bb = b;
    bb.gyro += dx.segment<3>(kBg);
    bb.accel += dx.segment<3>(kBa);
    const ImuCalibration c = ImuCalibrationFrom(layout, cal + dx.tail(layout.dim() - 15));
    Eigen::Matrix<double, 6, 1> out;
    Eigen::Vector3d t, v;
    CorrectImuIncrement(c, bb, dt, dtheta, dv, &t, &v);
    out << t, v;
    return out;
  };
  const ImuCalibration c = ImuCalibrationFrom(layout, cal);
  Eigen::Vector3d t0, v0;
  CorrectImuIncrement(c, b, dt, dtheta, dv, &t0, &v0);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> J =
      ImuCorrectionJacobian(layout, c, dt, dtheta, dv, t0, v0);
  ASSERT_EQ(J.cols(), layout.dim());
  for (int j = 0; j < layout.dim(); ++j) {
    const double h = 1e-6;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(layout.dim());
    e(j) = h;
    const Eigen::Matrix<double, 6, 1> fd = (correct(e) - correct(-e)) / (2.0 * h);
    // The columns are of order dt x the rates (1e-3 to 1e-1): central differences at h = 1e-6
    // are good to ~1e-10 of that.
    EXPECT_LT((J.col(j) - fd).norm(), 1e-9 * (1.0 + fd.norm())) << "column " << j;
    if (j < kBg) {
      EXPECT_EQ(J.col(j).norm(), 0.0) << "navigation column " << j;
    }
  }
}

TEST(ImuCalibration, TermsComeFromTheirNamedBlocks) {
  const StateLayout layout({"accel_misalignment", "gyro_g_sensitivity"});
  Eigen::VectorXd cal = Eigen::VectorXd::Zero(layout.dim() - 15);
  cal(0) = 1.0;      // accel xy
  cal(5) = 2.0;      // accel zy
  cal(6 + 5) = 3.0;  // S_g yz
  const ImuCalibration c = ImuCalibrationFrom(layout, cal);
  EXPECT_EQ(c.accel_misalignment(0, 1), 1.0);
  EXPECT_EQ(c.accel_misalignment(2, 1), 2.0);
  EXPECT_EQ(c.gyro_g_sensitivity(1, 2), 3.0);
  EXPECT_EQ(c.gyro_scale, Eigen::Vector3d::Zero());
  EXPECT_TRUE(HasImuCalibration(layout));
  EXPECT_FALSE(HasImuCalibration(StateLayout({"lever_arm"})));
  EXPECT_THROW(ImuCalibrationFrom(layout, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace seanav
