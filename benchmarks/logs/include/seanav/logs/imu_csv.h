// Raw IMU logs in CSV (or any delimited text) with a mapping file that says which column is
// what (docs/logs.md, "Raw IMU CSV"). The mapping (YAML) gives:
//   - the delimiter, the header lines to skip, the number of fields per row;
//   - the time column, its unit (s, ms, us, ns) and its base: `tick` (a counter such as ms since
//     power-up, put on GPST by a .tag file or a given start), `gpst_s` (s since the GPS epoch),
//     `gps_sow` (GPS seconds of week, with the week given);
//   - the gyro and accelerometer columns in sensor x, y, z order, a minus sign negating a column
//     (so axis order and signs are one list), their units (deg/s, rad/s, deg/h; g, m/s^2; or,
//     for increments, deg, rad; m/s) and whether they are rates or increments over the row;
//   - what to do with repeated rows (a row whose sensor fields equal the previous row's, its time
//     stamp aside: a logger reading the same sample twice): drop them and count them, or refuse;
//   - what to do with an incomplete last line (a log cut while being written): drop it and say
//     so, or refuse.
// Rows come out in the sensor frame, as mean rate and specific force over (t_prev, t] (the
// project's convention, core/imu.h): increments are divided by the stamp interval, so the first
// row of an increment log, which has no interval, is dropped and counted. The stamps' steps are
// summarised (jitter of a millisecond counter, gaps); nothing is resampled. Every error names the
// file, the line and the column (DataError, core/csv.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace seanav::logs {

struct ImuCsvMapping {
  enum class TimeBase { kTick, kGpstSeconds, kGpsSecondsOfWeek };
  enum class Policy { kDrop, kRefuse };

  char delimiter = ',';
  int header_lines = 0;     ///< lines skipped at the top
  int fields = 0;           ///< fields per row (0: any, at least the columns used)
  int time_column = 0;      ///< 1-based
  double time_scale = 1.0;  ///< s per time unit (ms: 1e-3)
  TimeBase time_base = TimeBase::kTick;
  int gps_week = -1;  ///< for kGpsSecondsOfWeek; -1: must be given at import
  /// 1-based columns of sensor x, y, z; negative: the column negated.
  int gyro_columns[3] = {0, 0, 0};
  int accel_columns[3] = {0, 0, 0};
  double gyro_scale = 1.0;   ///< rad/s (rad for increments) per unit of the file
  double accel_scale = 1.0;  ///< m/s^2 (m/s for increments) per unit of the file
  bool increments = false;   ///< columns are increments over the row, not rates
  Policy repeated_rows = Policy::kDrop;
  Policy incomplete_last_line = Policy::kDrop;
  /// The mapping file it came from and the units as written (for reports).
  std::string source, gyro_unit, accel_unit, time_unit;

  std::string Validate() const;  ///< empty if valid
};

/// Reads a mapping file (strict: unknown keys, bad units and columns name the line). Throws
/// DataError. The keys (docs/logs.md):
///   delimiter: ","          header_lines: 0        fields: 7
///   time: {column: 7, unit: ms, base: tick}        # base: tick | gpst_s | gps_sow (+ week: N)
///   gyro: {columns: [4, 5, 6], unit: deg/s}        # rates; for increments unit: rad|deg
///   accel: {columns: [1, 2, 3], unit: g}           # increments: unit m/s
///   increments: false
///   repeated_rows: drop     incomplete_last_line: drop      # or refuse
///   standard_gravity_m_s2: 9.80665                  # what 1 g is (optional)
ImuCsvMapping ReadImuMapping(const std::string& path);

struct ImuCsvRow {
  double time_s = 0.0;                            ///< the time column x time_scale (s)
  Eigen::Vector3d w_s = Eigen::Vector3d::Zero();  ///< mean rate over the row, sensor frame (rad/s)
  Eigen::Vector3d f_s = Eigen::Vector3d::Zero();  ///< mean specific force (m/s^2)
  std::size_t line = 0;
  /// Bytes of the file up to the end of this row's line, its newline included (where a stream
  /// logger's .tag byte offsets point), and whether the line ended in "\r\n".
  std::size_t end_byte = 0;
  bool crlf = false;
};

/// What the reader saw, for the import report. Nothing it left out goes unsaid.
struct ImuCsvReport {
  std::size_t lines = 0;                    ///< data lines read (header lines not counted)
  std::size_t rows = 0;                     ///< rows kept
  std::size_t repeated = 0;                 ///< repeated rows dropped
  std::vector<std::size_t> repeated_lines;  ///< the first few of them (up to 10)
  std::size_t incomplete_line = 0;          ///< line of a dropped incomplete last line (0: none)
  std::size_t first_increment_dropped = 0;  ///< 1 if an increment log's first row was dropped
  /// Stamp steps between kept rows, rounded to 0.1 ms, and how often each occurs (the jitter
  /// of a millisecond counter shows as 9/10/11 ms).
  std::map<double, std::size_t> step_ms_counts;
  double median_step_s = 0.0, min_step_s = 0.0, max_step_s = 0.0;
  /// Steps longer than 2.5 median steps, two or more samples missing (one missing sample shows
  /// in step_ms_counts): (time of the row after the gap, s; gap length, s).
  std::vector<std::pair<double, double>> gaps;
};

struct ImuCsv {
  std::vector<ImuCsvRow> rows;
  ImuCsvReport report;
};

/// Reads an IMU log with its mapping. Stamps must strictly increase (after repeated rows are
/// dropped); a non-number, a wrong field count, a non-finite value name line and column.
ImuCsv ReadImuCsv(const std::string& path, const ImuCsvMapping& mapping);

/// The report as text lines ("rows 54860 read, 1138 repeated dropped (lines 16, 24, ...)").
std::vector<std::string> ImuCsvReportLines(const ImuCsvReport& r);

}  // namespace seanav::logs
