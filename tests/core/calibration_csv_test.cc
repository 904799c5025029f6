// calibration.csv (core/trajectory_io.h): the column names from the layout's blocks with their
// units, each epoch's estimates and 1-sigma read back exactly, and a trajectory without blocks
// refused; bound.csv's calibration columns.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("seanav_calibration_csv_test_" + std::to_string(::getpid()) + ".csv"))
                               .string();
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

// bound.csv with calibration blocks: each element's S, F and L bounds after the navigation's.
TEST(CalibrationCsv, BoundsCarryEachElementsThreeSigmas) {
  Trajectory t;
  t.estimator = "crlb";
  t.layout = StateLayout({"gyro_scale"});
  BoundEpoch b;
  b.t = SecondsToNs(2.0);
  b.smoothing = b.filtering = b.lag = Vector15d::Constant(0.5);
  b.calibration_smoothing = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  b.calibration_filtering = Eigen::Vector3d(4e-3, 5e-3, 6e-3);
  b.calibration_lag = Eigen::Vector3d(7e-3, 8e-3, 9e-3);
  t.bounds.push_back(b);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("seanav_bound_csv_test_" + std::to_string(::getpid()) + ".csv"))
                               .string();
  WriteBoundCsv(path, t);
  // The header and the one row, split at the commas.
  std::ifstream in(path);
  std::string header, row, extra;
  ASSERT_TRUE(std::getline(in, header) && std::getline(in, row));
  EXPECT_FALSE(std::getline(in, extra));
  const auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  const std::vector<std::string> names = split(header), values = split(row);
  ASSERT_EQ(names.size(), 1u + 3u * 15u + 3u * 3u);
  ASSERT_EQ(values.size(), names.size());
  EXPECT_EQ(names[1], "S_sigma_n_m");
  const std::vector<std::string> last9(names.end() - 9, names.end());
  const std::vector<std::string> expected = {
      "S_sigma_gyro_scale_x", "S_sigma_gyro_scale_y", "S_sigma_gyro_scale_z",
      "F_sigma_gyro_scale_x", "F_sigma_gyro_scale_y", "F_sigma_gyro_scale_z",
      "L_sigma_gyro_scale_x", "L_sigma_gyro_scale_y", "L_sigma_gyro_scale_z"};
  EXPECT_EQ(last9, expected);
  const std::size_t first = names.size() - 9;
  for (int i = 0; i < 9; ++i) {
    const Eigen::VectorXd& v = i < 3   ? b.calibration_smoothing
                               : i < 6 ? b.calibration_filtering
                                       : b.calibration_lag;
    EXPECT_EQ(std::stod(values[first + static_cast<std::size_t>(i)]), v(i % 3)) << i;
  }
  // An epoch whose calibration bounds do not fit the layout is refused.
  t.bounds[0].calibration_lag = Eigen::Vector2d(1.0, 2.0);
  EXPECT_THROW(WriteBoundCsv(path, t), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace seanav
