// calibration.csv (core/trajectory_io.h): the column names from the layout's blocks with their
// units, each epoch's estimates and 1-sigma read back exactly, and a trajectory without blocks
// refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "seanav/core/csv.h"
#include "seanav/core/trajectory_io.h"

namespace seanav {
namespace {

TEST(CalibrationCsv, ColumnsNameEveryElementWithItsUnit) {
  const std::vector<std::string> cols =
      CalibrationColumns(StateLayout({"time_offset", "gyro_scale", "gyro_misalignment"}));
  const std::vector<std::string> expected = {"gyro_scale_x",
                                             "gyro_scale_y",
                                             "gyro_scale_z",
                                             "gyro_misalignment_xy_rad",
                                             "gyro_misalignment_xz_rad",
                                             "gyro_misalignment_yx_rad",
                                             "gyro_misalignment_yz_rad",
                                             "gyro_misalignment_zx_rad",
                                             "gyro_misalignment_zy_rad",
                                             "time_offset_dt_s"};
  EXPECT_EQ(cols, expected);
  EXPECT_EQ(CalibrationColumns(StateLayout({"gyro_g_sensitivity"}))[5],
            "gyro_g_sensitivity_yz_rad_s_per_m_s2");
  EXPECT_EQ(CalibrationColumns(StateLayout({"lever_arm"}))[0], "lever_arm_forward_m");
  EXPECT_TRUE(CalibrationColumns(StateLayout()).empty());
}

TEST(CalibrationCsv, WritesEachEpochsEstimatesAndSigmas) {
  Trajectory t;
  t.estimator = "eskf";
  t.layout = StateLayout({"accel_scale", "time_offset"});
  for (int k = 0; k < 2; ++k) {
    EstimateEpoch e;
    e.t = SecondsToNs(1.5 * k);
    e.calibration = Eigen::Vector4d(1e-3 * k, -2e-3, 3.25e-4, 0.125);
    e.calibration_P = Eigen::Vector4d(1e-6, 4e-6, 9e-6, 2.5e-5).asDiagonal();
    e.calibration_P(0, 1) = e.calibration_P(1, 0) = 1e-7;  // cross terms are not written
    t.epochs.push_back(e);
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "seanav_calibration_csv_test.csv").string();
  WriteCalibrationCsv(path, t);
  std::vector<std::string> cols = {"t_s"};
  for (const char* c : {"accel_scale_x", "accel_scale_y", "accel_scale_z", "time_offset_dt_s"})
    cols.push_back(c);
  for (const char* c : {"accel_scale_x", "accel_scale_y", "accel_scale_z", "time_offset_dt_s"})
    cols.push_back(std::string("sigma_") + c);
  CsvReader r(path, cols);
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(r.Next());
    EXPECT_EQ(r.Time(0), t.epochs[k].t);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(r.Number(1 + i), t.epochs[k].calibration(i));
      EXPECT_EQ(r.Number(5 + i), std::sqrt(t.epochs[k].calibration_P(i, i)));
    }
  }
  EXPECT_FALSE(r.Next());
  std::filesystem::remove(path);
  Trajectory none;
  EXPECT_THROW(WriteCalibrationCsv(path, none), std::invalid_argument);
}

}  // namespace
}  // namespace seanav
