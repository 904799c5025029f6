// The text formats of the i2Nav group's open GNSS/INS data sets (Wuhan University), read by their
// KF-GINS (EKF) and OB_GINS (optimization) programs and used by awesome-gins-datasets
// (docs/logs.md, "KF-GINS / OB_GINS"). Whitespace-separated numbers, one row a line, no header:
//   IMU   (7 columns; 8 in OB_GINS, the last an odometer speed, m/s): GPS seconds of week (s),
//         angle increments x y z (rad), velocity increments x y z (m/s), body axes
//         forward-right-down, each row the increments over (previous row, this row];
//   GNSS  (7 columns): seconds of week, latitude, longitude (deg), ellipsoidal height (m),
//         position sigmas north, east, down (m); or 13 columns with the velocity north, east,
//         down (m/s) after the height and its sigmas (m/s) after the position sigmas;
//   truth (.nav, 11 columns): GPS week, seconds of week, latitude, longitude (deg), height (m),
//         velocity north, east, down (m/s), roll, pitch, yaw (deg; ZYX, yaw from north) of the
//         IMU. Some .nav files write week 0 (unknown).
// The IMU and GNSS rows carry no week: their readers take it as an argument. Every error names
// the file, the line and the column and says what was expected (DataError, core/csv.h).
// KfGinsToDataset turns the three files into the project's data set.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/logs/rtklib_pos.h"

namespace seanav::logs {

/// How a row with the time of the previous row is taken, in every reader.
enum class RepeatedRows {
  kRefuse,  ///< refused, naming its line
  /// dropped and its line listed if it repeats the previous row exactly (the same text in
  /// every column, as a logger writing a row twice); a row with the same time and other values
  /// is still refused: which of the two is right is not known.
  kDropExact,
};

struct KfGinsImuOptions {
  /// Nominal rate (Hz): the first row and the row after a gap are taken to cover 1/rate_hz,
  /// as KF-GINS and OB_GINS take them (their data sets are 200 Hz).
  double rate_hz = 200.0;
  /// An interval between two rows longer than this (s) is a gap (samples lost): the row after
  /// it is taken to cover 1/rate_hz and its line is listed. KF-GINS's threshold.
  double max_interval_s = 0.1;
  /// Refused (with the row's implied rate) above these: increments in degrees, or rates and
  /// specific forces written where increments belong, or a time stamp far too close to the
  /// previous one. Above the ranges of MEMS and tactical IMUs (2000 deg/s, 16-40 g).
  double max_rate_rad_s = 50.0;            ///< |dtheta| / dt, rad/s
  double max_specific_force_m_s2 = 400.0;  ///< |dv| / dt, m/s^2 (about 40 g)
  RepeatedRows repeated = RepeatedRows::kRefuse;

  std::string Validate() const;  ///< empty if valid
};

struct KfGinsImuRow {
  GpstNs gpst = 0;                                     ///< end of the interval, GPST
  TimeNs dt = 0;                                       ///< ns the increments cover, > 0
  Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero();  ///< rad, FRD
  Eigen::Vector3d dv_b = Eigen::Vector3d::Zero();      ///< m/s, FRD
  double odometer_m_s = 0.0;  ///< the 8th column (OB_GINS), m/s; 0 without one
  bool after_gap = false;     ///< the interval before it exceeded max_interval_s
  std::size_t line = 0;       ///< line in the file
};

struct KfGinsImuFile {
  bool has_odometer = false;  ///< 8 columns
  std::vector<KfGinsImuRow> rows;
  std::vector<std::size_t> repeated_lines;  ///< exact repeats dropped (RepeatedRows::kDropExact)
  std::vector<std::size_t> gap_lines;       ///< rows after a gap
};

/// Reads an IMU text file whose seconds of week are in GPS week `gps_week` (>= 0). The times
/// must strictly increase (see options.repeated). Throws DataError.
KfGinsImuFile ReadKfGinsImu(const std::string& path, int gps_week,
                            const KfGinsImuOptions& options = {});

struct KfGinsGnssRow {
  GpstNs gpst = 0;  ///< GPST of the fix
  GnssFix fix;      ///< fix.t is 0: the caller puts it on its data set's time base
  std::size_t line = 0;
};

struct KfGinsGnssFile {
  bool has_velocity = false;  ///< 13 columns
  std::vector<KfGinsGnssRow> rows;
  std::vector<std::size_t> repeated_lines;
};

/// Reads a GNSS text file (7 or 13 columns, the same in every row) in GPS week `gps_week`.
/// Sigmas must be > 0. Throws DataError.
KfGinsGnssFile ReadKfGinsGnss(const std::string& path, int gps_week,
                              RepeatedRows repeated = RepeatedRows::kRefuse);

struct KfGinsNavRow {
  GpstNs gpst = 0;  ///< from the row's week and seconds of week
  int week = 0;
  earth::Geodetic pos;                                       ///< IMU lat, lon (rad), h (m)
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             ///< m/s, NED
  double roll = 0.0, pitch = 0.0, yaw = 0.0;                 ///< rad, as in the file (ZYX)
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  ///< from the angles (core/so3.h)
  std::size_t line = 0;
};

struct KfGinsNavFile {
  std::vector<KfGinsNavRow> rows;
  std::vector<std::size_t> repeated_lines;
};

/// Reads a .nav file (11 columns: truth, or a KF-GINS result). Throws DataError.
KfGinsNavFile ReadKfGinsNav(const std::string& path, RepeatedRows repeated = RepeatedRows::kRefuse);

/// The files of one data set. nav may be empty (no truth).
struct KfGinsFiles {
  std::string imu;
  std::string gnss;
  std::string nav;
};

/// The conversion's parameters, in the units of KF-GINS's configuration file (its keys in
/// brackets) so an importer maps them one to one.
struct KfGinsOptions {
  std::string name = "kfgins";     ///< DatasetInfo::name
  std::string imu_grade = "real";  ///< DatasetInfo::imu_grade (the IMU's name, say)
  /// GPS week of the IMU and GNSS files' seconds of week. -1: the week of the .nav's first row
  /// (then a .nav is needed; some write 0, which then stands). >= 0 overrides it.
  int gps_week = -1;
  /// [starttime], [endtime]: seconds of week in gps_week. start -1: the first IMU row. The data
  /// set's t = 0 is the last IMU row at or before the start (so each row kept covers its own
  /// interval); end -1: the last IMU row. IMU rows at or before t = 0 and after the end, GNSS
  /// fixes outside (0, last IMU row] and truth rows outside [0, last IMU row] are left out and
  /// counted.
  double start_sow_s = -1.0;
  double end_sow_s = -1.0;
  KfGinsImuOptions imu;
  RepeatedRows repeated_gnss = RepeatedRows::kRefuse;
  RepeatedRows repeated_nav = RepeatedRows::kRefuse;
  /// [antlever] the antenna from the IMU, forward, right, down (m).
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
  /// Take the 13-column GNSS file's velocity as fixes' velocity (KF-GINS itself reads only the
  /// position); false leaves it out, and the report says so.
  bool use_gnss_velocity = true;

  /// [imunoise]: arw, vrw, gbstd, abstd, corrtime; gsstd, asstd. The Gauss-Markov biases of
  /// KF-GINS (steady-state sigma s, correlation time tau) become the turn-on sigma s and a
  /// random walk of density s sqrt(2 / tau) (the driving noise of the Gauss-Markov process,
  /// q = 2 s^2 / tau: Gelb, Applied Optimal Estimation, 1974, table 3.8-1), which matches it
  /// over times short against tau and is wider beyond.
  double arw_deg_sqrt_h = 0.0;       ///< gyro white noise, deg/sqrt(h)
  double vrw_m_s_sqrt_h = 0.0;       ///< accel white noise, m/s/sqrt(h)
  double gyro_bias_std_deg_h = 0.0;  ///< deg/h
  double accel_bias_std_mgal = 0.0;  ///< mGal (1 mGal = 1e-5 m/s^2)
  double bias_corr_time_h = 1.0;     ///< h, > 0
  double gyro_scale_std_ppm = 0.0;   ///< into DatasetInfo::imu_unmodelled (estimators: noise)
  double accel_scale_std_ppm = 0.0;  ///< ppm

  /// The initial estimate: from the truth at t = 0 (interpolated between its rows), or, false
  /// or without a .nav, from the values below ([initpos], [initvel], [initatt]).
  bool initial_from_truth = true;
  Eigen::Vector3d initial_pos_deg_deg_m = Eigen::Vector3d::Zero();    ///< lat, lon (deg), h (m)
  Eigen::Vector3d initial_vel_n_m_s = Eigen::Vector3d::Zero();        ///< north, east, down
  Eigen::Vector3d initial_rpy_deg = Eigen::Vector3d::Zero();          ///< roll, pitch, yaw (ZYX)
  Eigen::Vector3d initial_gyro_bias_deg_h = Eigen::Vector3d::Zero();  ///< [initgyrbias]
  Eigen::Vector3d initial_accel_bias_mgal = Eigen::Vector3d::Zero();  ///< [initaccbias]
  /// Initial sigmas ([initposstd], [initvelstd], [initattstd]). The attitude's are the
  /// components of phi_n north, east, down (core/noise.h); KF-GINS gives roll, pitch, yaw
  /// sigmas, which are those when the roll and pitch sigmas are equal.
  Eigen::Vector3d initial_sigma_pos_m = Eigen::Vector3d(0.1, 0.1, 0.2);
  Eigen::Vector3d initial_sigma_vel_m_s = Eigen::Vector3d(0.05, 0.05, 0.05);
  Eigen::Vector3d initial_sigma_att_deg = Eigen::Vector3d(0.1, 0.1, 0.5);
  /// Initial bias sigmas; <= 0 (default): the bias sigmas above, as KF-GINS does.
  double initial_sigma_gyro_bias_deg_h = 0.0;
  double initial_sigma_accel_bias_mgal = 0.0;

  std::string Validate() const;  ///< empty if valid
};

/// What the conversion left out or assumed, for the import report.
struct KfGinsReport {
  GpstNs gpst_start = 0;  ///< GPST of the data set's t = 0 (no field of the data set holds it)
  int gps_week = 0;       ///< the week the IMU and GNSS files were read in
  std::size_t imu_rows_read = 0;
  std::size_t imu_before_start = 0, imu_after_end = 0;  ///< IMU rows left out
  std::size_t gnss_outside = 0, truth_outside = 0;      ///< fixes and truth rows left out
  std::vector<std::size_t> imu_repeated_lines, gnss_repeated_lines, nav_repeated_lines;
  std::vector<std::size_t> imu_gap_lines;  ///< rows after a gap, among those kept
  bool odometer_left_out = false;          ///< the IMU file had an odometer column
  bool gnss_velocity_left_out = false;     ///< use_gnss_velocity was false
  bool initial_from_truth = false;

  /// One line per item, e.g. "IMU: 2 repeated rows dropped (lines 5, 9)".
  std::vector<std::string> Lines() const;
};

/// Reads the files and makes the data set: WGS-84, model "real"; IMU rows as mean rates and
/// specific forces over their intervals (dtheta / dt, dv / dt, with dt the row's interval from
/// ReadKfGinsImu); GNSS fixes with their sigmas; the .nav as the truth of the IMU, with the
/// antenna from the lever arm and zero biases (the files give none); the GNSS rate and nominal
/// sigmas from the fixes (median interval, median sigmas). Throws DataError for bad files and
/// std::invalid_argument for bad options.
Dataset KfGinsToDataset(const KfGinsFiles& files, const KfGinsOptions& options,
                        KfGinsReport* report = nullptr);

/// KF-GINS's own configuration file (YAML; its repository's dataset/kf-gins.yaml) as the files
/// and options above: imupath, gnsspath (relative to the working directory, as KF-GINS takes
/// them), imudatalen (7 or 8), imudatarate, starttime, endtime, initpos, initvel, initatt,
/// initgyrbias, initaccbias, initposstd, initvelstd, initattstd, initbgstd, initbastd,
/// imunoise {arw, vrw, gbstd, abstd, gsstd, asstd, corrtime}, antlever; outputpath is read and
/// not used. The initial state is the config's (initial_from_truth false), as KF-GINS starts.
/// Per-axis noise lists become one value per sensor, the largest of the three (seanav's noise
/// model is per sensor); `notes` says where the axes differed. Initial scale-factor errors
/// (initgyrscale, initaccscale, initsgstd, initsastd) other than zero are refused: seanav does
/// not estimate scale factors yet. `truth_nav` (optional) is the .nav truth. Strict: an
/// unknown key or a bad value names the file and line (DataError).
struct KfGinsConfig {
  KfGinsFiles files;
  KfGinsOptions options;
  std::vector<std::string> notes;
};
KfGinsConfig ReadKfGinsConfig(const std::string& path, const std::string& truth_nav = "");

}  // namespace seanav::logs
