// The raw IMU CSV reader and its mapping file, on small files written here: units, axis order
// and signs, increments over jittered stamps, repeated rows dropped (counted, with their lines)
// or refused, an incomplete last line, the stamp steps' summary and gaps, and refusals naming
// line and column. Then the shared drive log, if it is there.
#include "seanav/logs/imu_csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "seanav/core/csv.h"

namespace seanav::logs {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_imu_csv_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

const char* kMapping =
    "delimiter: \",\"\n"
    "fields: 7\n"
    "time: {column: 7, unit: ms}\n"
    "accel: {columns: [1, 2, 3], unit: g}\n"
    "gyro: {columns: [4, 5, 6], unit: deg/s}\n";

ImuCsvMapping Mapping(const std::string& text, const std::string& name = "map.yaml") {
  return ReadImuMapping(Write(name, text));
}

std::string MappingError(const std::string& text) {
  try {
    (void)Mapping(text, "bad_map.yaml");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

std::string ReadError(const std::string& csv, const ImuCsvMapping& m) {
  try {
    (void)ReadImuCsv(Write("bad.csv", csv), m);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(ImuCsv, UnitsAndColumnsBecomeSiInTheSensorFrame) {
  const ImuCsvMapping m = Mapping(kMapping);
  const ImuCsv r = ReadImuCsv(Write("units.csv",
                                    "0.5,-1,2,90,-180,45,1000\n"
                                    "0.25,0,1,0,0,360,1010\n"),
                              m);
  ASSERT_EQ(r.rows.size(), 2u);
  const double g = 9.80665;  // the mapping's default standard gravity
  EXPECT_DOUBLE_EQ(r.rows[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(r.rows[1].time_s, 1.01);
  EXPECT_DOUBLE_EQ(r.rows[0].f_s.x(), 0.5 * g);
  EXPECT_DOUBLE_EQ(r.rows[0].f_s.y(), -g);
  EXPECT_DOUBLE_EQ(r.rows[0].f_s.z(), 2 * g);
  EXPECT_DOUBLE_EQ(r.rows[0].w_s.x(), kPi / 2);
  EXPECT_DOUBLE_EQ(r.rows[0].w_s.y(), -kPi);
  EXPECT_DOUBLE_EQ(r.rows[0].w_s.z(), kPi / 4);
  EXPECT_DOUBLE_EQ(r.rows[1].w_s.z(), 2 * kPi);
  EXPECT_EQ(r.rows[1].line, 2u);
}

TEST(ImuCsv, ColumnOrderAndSignsAreOneList) {
  // Sensor x is file column 2, y is minus column 1, z is minus column 3; time in s, first.
  const ImuCsvMapping m = Mapping(
      "delimiter: \";\"\nheader_lines: 1\n"
      "time: {column: 7, unit: s}\n"
      "gyro: {columns: [5, -4, -6], unit: rad/s}\n"
      "accel: {columns: [2, -1, -3], unit: m/s^2}\n");
  const ImuCsv r = ReadImuCsv(Write("order.csv",
                                    "ax;ay;az;gx;gy;gz;t\n"
                                    "1 ; 2;3;0.1;0.2;0.3;5.0\n"),
                              m);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.rows[0].f_s, Eigen::Vector3d(2, -1, -3));
  EXPECT_EQ(r.rows[0].w_s, Eigen::Vector3d(0.2, -0.1, -0.3));
  EXPECT_EQ(r.rows[0].line, 2u);
  EXPECT_EQ(r.report.lines, 1u);
}

TEST(ImuCsv, IncrementsOverJitteredStampsGiveTheExactRate) {
  // A constant 0.3 rad/s and 2 m/s^2, written as increments over 9, 10, 11 ms steps: each row's
  // increment divided by its own interval gives the rate back; the first row has no interval.
  const ImuCsvMapping m = Mapping(
      "time: {column: 1, unit: ms}\nincrements: true\n"
      "gyro: {columns: [2, 3, 4], unit: rad}\naccel: {columns: [5, 6, 7], unit: m/s}\n");
  std::string csv;
  const int stamps[] = {100, 109, 119, 130, 140};
  for (int i = 0; i < 5; ++i) {
    const double dt = i ? (stamps[i] - stamps[i - 1]) * 1e-3 : 0.01;
    char line[200];
    std::snprintf(line, sizeof line, "%d,%.17g,0,0,0,%.17g,0\n", stamps[i], 0.3 * dt, 2.0 * dt);
    csv += line;
  }
  const ImuCsv r = ReadImuCsv(Write("inc.csv", csv), m);
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.report.first_increment_dropped, 1u);
  for (const ImuCsvRow& row : r.rows) {
    EXPECT_NEAR(row.w_s.x(), 0.3, 1e-12);
    EXPECT_NEAR(row.f_s.y(), 2.0, 1e-12);
  }
  // Steps between the rows kept (109, 119, 130, 140 ms): 10, 11, 10.
  EXPECT_EQ(r.report.step_ms_counts.at(10.0), 2u);
  EXPECT_EQ(r.report.step_ms_counts.at(11.0), 1u);
  EXPECT_EQ(r.report.step_ms_counts.size(), 2u);
}

TEST(ImuCsv, RepeatedRowsAreDroppedAndCountedOrRefused) {
  // Line 3 repeats line 2's sensor values 8 ms later (a logger reading the sample twice); line 5
  // repeats line 4 with the same values but that is a different row from line 3.
  const std::string csv =
      "0,0,1,0,0,0,1000\n"
      "0.1,0,1,0,0,0,1010\n"
      "0.1,0,1,0,0,0,1018\n"
      "0.2,0,1,0,0,0,1030\n"
      "0.2,0,1,0,0,0,1039\n"
      "0.3,0,1,0,0,0,1050\n";
  const ImuCsv r = ReadImuCsv(Write("rep.csv", csv), Mapping(kMapping));
  EXPECT_EQ(r.report.lines, 6u);
  EXPECT_EQ(r.rows.size(), 4u);
  EXPECT_EQ(r.report.repeated, 2u);
  EXPECT_EQ(r.report.repeated_lines, (std::vector<std::size_t>{3, 5}));
  // The row after a dropped repeat covers the interval from the last kept row.
  EXPECT_NEAR(r.rows[2].time_s - r.rows[1].time_s, 0.02, 1e-12);
  const std::string e =
      ReadError(csv, Mapping(std::string(kMapping) + "repeated_rows: refuse\n", "refuse.yaml"));
  EXPECT_NE(e.find("bad.csv:3: "), std::string::npos) << e;
  EXPECT_NE(e.find("repeats the previous row"), std::string::npos) << e;
}

TEST(ImuCsv, AnIncompleteLastLineIsDroppedAndSaidOrRefused) {
  const std::string csv = "0,0,1,0,0,0,1000\n0,0,1,0,0,0.1,1010\n0,0,1,0.5,0";
  const ImuCsv r = ReadImuCsv(Write("cut.csv", csv), Mapping(kMapping));
  EXPECT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.report.incomplete_line, 3u);
  // A number cut in the middle ("1.0e") is incomplete too.
  const ImuCsv r2 =
      ReadImuCsv(Write("cut2.csv", "0,0,1,0,0,0,1000\n0,0,1,0,0,0.1,1.0e"), Mapping(kMapping));
  EXPECT_EQ(r2.rows.size(), 1u);
  EXPECT_EQ(r2.report.incomplete_line, 2u);
  const std::string e = ReadError(
      csv, Mapping(std::string(kMapping) + "incomplete_last_line: refuse\n", "cutref.yaml"));
  EXPECT_NE(e.find("bad.csv:3: expected 7 fields"), std::string::npos) << e;
  // The same short line with a newline after it is not a cut log: refused whatever the policy.
  const std::string e2 = ReadError("0,0,1,0,0,0,1000\n0,0,1,0.5,0\n", Mapping(kMapping));
  EXPECT_NE(e2.find("bad.csv:2: expected 7 fields"), std::string::npos) << e2;
}

TEST(ImuCsv, StepsAreSummarisedAndGapsListed) {
  std::string csv;
  int t = 0;
  for (int i = 0; i < 50; ++i) {
    t += (i == 30) ? 2500 : (i % 4 == 3 ? 11 : 10);
    csv += "0," + std::to_string(i) + ",1,0,0,0," + std::to_string(t) + "\n";
  }
  const ImuCsv r = ReadImuCsv(Write("gap.csv", csv), Mapping(kMapping));
  EXPECT_NEAR(r.report.median_step_s, 0.010, 1e-12);
  EXPECT_NEAR(r.report.max_step_s, 2.5, 1e-12);
  ASSERT_EQ(r.report.gaps.size(), 1u);
  EXPECT_NEAR(r.report.gaps[0].second, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.report.gaps[0].first, r.rows[30].time_s);
  EXPECT_EQ(r.report.step_ms_counts.at(11.0), 12u);
  const std::vector<std::string> lines = ImuCsvReportLines(r.report);
  ASSERT_GE(lines.size(), 4u);
  EXPECT_NE(lines.back().find("gaps (steps > 2.5 median steps): 1"), std::string::npos)
      << lines.back();
}

TEST(ImuCsv, BadRowsNameLineAndColumn) {
  const ImuCsvMapping m = Mapping(kMapping);
  std::string e = ReadError("0,0,1,0,0,0,1000\n0,x,1,0,0,0,1010\n", m);
  EXPECT_NE(e.find("bad.csv:2:3: accel: expected a finite number, got 'x'"), std::string::npos)
      << e;
  e = ReadError("0,0,1,0,0,0,1000\n0,0,1,0,0,0.1,1000\n", m);
  EXPECT_NE(e.find("bad.csv:2:15: time 1000 does not increase"), std::string::npos) << e;
  e = ReadError("0,0,1,0,0,nan,1000\n", m);
  EXPECT_NE(e.find("bad.csv:1:11: gyro"), std::string::npos) << e;
  e = ReadError("0,0,1,0,0,0,1000,5\n", m);
  EXPECT_NE(e.find("bad.csv:1: expected 7 fields separated by ',', found 8"), std::string::npos)
      << e;
}

TEST(ImuCsv, MappingErrorsNameTheLine) {
  std::string e = MappingError(std::string(kMapping) + "colour: red\n");
  EXPECT_NE(e.find("bad_map.yaml:6: mapping: unknown key 'colour'"), std::string::npos) << e;
  e = MappingError(
      "time: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: ft/s^2}\n"
      "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  EXPECT_NE(e.find("bad_map.yaml:2: mapping.accel.unit: expected m/s^2, g or mg"),
            std::string::npos)
      << e;
  e = MappingError(
      "fields: 6\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: g}\n"
      "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  EXPECT_NE(e.find("beyond the 6 fields"), std::string::npos) << e;
  e = MappingError(
      "time: {column: 7, unit: ms}\naccel: {columns: [1, 0, 3], unit: g}\n"
      "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  EXPECT_NE(e.find("bad_map.yaml:2: mapping.accel.columns: expected a 1-based column"),
            std::string::npos)
      << e;
  e = MappingError(
      "increments: true\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: m/s}\n"
      "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  EXPECT_NE(e.find("mapping.gyro.unit: expected rad or deg (increments)"), std::string::npos) << e;
}

// The shared drive log (not ours; ../shared/data/rtklibexplorer_drive/, its README).
TEST(ImuCsv, SharedDriveLogIfPresent) {
  const fs::path dir =
      fs::path(SEANAV_SOURCE_DIR) / ".." / "shared" / "data" / "rtklibexplorer_drive";
  if (!fs::exists(dir / "imu_1934.csv"))
    GTEST_SKIP() << "the shared drive log is not at " << dir << " (it is not part of seanav)";
  const ImuCsvMapping m = ReadImuMapping(
      (fs::path(SEANAV_SOURCE_DIR) / "data/logs/rtklibexplorer_drive/imu_mapping.yaml").string());
  const ImuCsv r = ReadImuCsv((dir / "imu_1934.csv").string(), m);
  // Counted with an independent script (Python) on the file: 54860 lines; 1138 rows repeat the
  // previous row's six sensor fields 8 or 9 ms later; steps of 8-11 ms.
  EXPECT_EQ(r.report.lines, 54860u);
  EXPECT_EQ(r.report.repeated, 1138u);
  EXPECT_EQ(r.rows.size(), 54860u - 1138u);
  EXPECT_NEAR(r.report.median_step_s, 0.010, 1e-9);
  // A repeated row stands where a new sample should have been: the row after it comes 18-19 ms
  // after the last kept one (one sample lost, not a gap); no step is longer.
  EXPECT_EQ(r.report.step_ms_counts.at(18.0) + r.report.step_ms_counts.at(19.0), 1138u);
  EXPECT_TRUE(r.report.gaps.empty());
  EXPECT_NEAR(r.report.max_step_s, 0.019, 1e-9);
  // At rest at the start: |f| near g (a consumer accelerometer: within 2%).
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int i = 0; i < 1000; ++i) f += r.rows[i].f_s / 1000.0;
  EXPECT_NEAR(f.norm(), 9.81, 0.2);
}

}  // namespace
}  // namespace seanav::logs
