// Importing a real log into the project's data set (docs/logs.md, "seanav-import"): an IMU log
// read through its mapping (imu_csv.h) and put on GPST by a .tag file (rtklib_tag.h) or a given
// start, GNSS solutions from an RTKLIB .pos file (rtklib_pos.h), the mounting (IMU to body
// rotation, lever arms), the time offsets, and the IMU noise the estimators are to assume. The
// import config (YAML) says all of it; the import report says what was read, dropped and why.
//
// Time: the data set's t = 0 is the GPST of the first IMU row kept (after the IMU time offset),
// which is also the initial estimate's time; IMU rows follow from the second on (a row is the
// mean over (t_prev, t]). A fix before the first IMU row or after the last is dropped and
// counted. GNSS fixes may fall anywhere between IMU rows: the estimators split the IMU interval
// there (core/imu.h, ImuIncrement::Part).
//
// Mounting: rows are rotated from the sensor frame into the body frame (FRD) by C_bs, the
// product of the configured rotations; the lever arms are given from a reference point of the
// vessel or vehicle in body axes, and the data set keeps the antenna from the IMU
// (GnssSetup::lever_arm_b = antenna - imu).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/logs/gnss_timing.h"
#include "seanav/logs/imu_csv.h"
#include "seanav/logs/rtklib_pos.h"

namespace seanav::logs {

struct ImportConfig {
  std::string source;  ///< the config file (paths in it are relative to its folder)
  std::string name, description;
  Platform platform = Platform::kUnknown;  ///< `platform`: what carries the sensors
  /// Folder of the log's files (relative to the config's folder; `seanav-import --log-dir`
  /// overrides it).
  std::string log_dir;

  // IMU
  std::string imu_file, imu_mapping, imu_tag;  ///< imu_tag empty: start_gpst must be set
  /// GPST of the first row (ns since the GPS epoch) when no tag file is given (tick time base).
  GpstNs imu_start_gpst = 0;
  bool imu_start_given = false;
  /// How the rows are put on GPST with a tag file (tick time base): `tick` (default): the first
  /// row at the tag's start, the rest by their tick; `arrival`: by their tick, shifted by the
  /// median over rows of (arrival - tick time), a row's arrival being the time the tag file says
  /// its last byte had been written. The logger's host received the rows some 100 ms after the
  /// tag's start; `arrival` stamps them as received, as RTKLIB does, and the offset below then
  /// takes off the transport delay.
  bool arrival_timing = false;
  /// `imu.stamps`: `logged` (default): each row at its stamp; `regular`: each row at the local
  /// straight line through the stamps of the rows within regular_window_s around it (sample
  /// index against time; the segments between gaps apart). An IMU samples on its own clock; a
  /// logger that stamps each row when it reads it adds its read jitter, which integrates a
  /// vibrating platform's rates into angle and velocity errors (docs/logs.md, "Stamps").
  bool regular_stamps = false;
  double regular_window_s = 0.5;
  /// s added to the IMU stamps: t_true = t_stamp + offset (the drive log: -0.125 s on its
  /// arrival times, a logging delay; docs/logs.md).
  double imu_time_offset_s = 0.0;
  ImuNoiseParams imu_noise;            ///< the estimators' noise model (dataset.yaml units)
  ImuUnmodelledErrors imu_unmodelled;  ///< optional

  // Mounting
  /// C_bs: sensor to body. Given as a list of (roll, pitch, yaw) deg rotations, each
  /// R = Rz(yaw) Ry(pitch) Rx(roll), applied to sensor vectors in the order listed (the first
  /// turns the sensor frame first): C_bs = R_n ... R_2 R_1.
  Eigen::Matrix3d C_bs = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> rotations_deg;                    ///< as written, for the record
  Eigen::Vector3d imu_position_m = Eigen::Vector3d::Zero();      ///< from the reference, b (m)
  Eigen::Vector3d antenna_position_m = Eigen::Vector3d::Zero();  ///< from the reference, b (m)

  // GNSS
  std::string gnss_file;
  PosOptions pos;
  bool gnss_velocity = true;    ///< use the .pos velocities when the file has them
  double gnss_latency_s = 0.0;  ///< GnssSetup::latency
  /// `gnss.velocity_latency_s`: the velocities' latency (GnssSetup::velocity_latency), a number
  /// (s), or `auto`: the positions' latency plus what the .pos itself says of its velocities'
  /// time of validity (EstimateVelocityLatency, logs/gnss_timing.h). Absent: the positions'.
  std::optional<double> gnss_velocity_latency_s;
  bool gnss_velocity_latency_auto = false;
  /// Nominal sigmas for dataset.yaml (each fix keeps its own): the median of the file's if 0.
  Eigen::Vector3d nominal_sigma_pos_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d nominal_sigma_vel_m_s = Eigen::Vector3d::Zero();

  // Initial estimate at t = 0 (the first IMU row): position and velocity from the GNSS fixes
  // (interpolated, moved from the antenna to the IMU), roll and pitch from the mean specific
  // force over `level_s` (the vehicle at rest or moving steadily), yaw as given: a real log has
  // no initial heading. seanav-import can replace it by an alignment (solvers/alignment.h).
  double initial_yaw_deg = 0.0;
  /// `initial.yaw_deg: first_course`: the yaw is the course of the first `course_distance_m`
  /// the antenna moves from where it was at t = 0, for a platform that starts at rest and whose
  /// heading is its course when it sets off (a car; a vessel without drift), turned by 180 deg
  /// if the IMU says it set off backwards (ImportReport::first_course).
  bool initial_yaw_first_course = false;
  double course_distance_m = 2.0;
  double level_s = 1.0;
  InitialSigmas initial_sigma;
  Eigen::Vector3d initial_sigma_b_g = Eigen::Vector3d::Zero();  ///< rad/s (0: the noise prior)
  Eigen::Vector3d initial_sigma_b_a = Eigen::Vector3d::Zero();  ///< m/s^2 (0: the noise prior)

  std::string Validate() const;
  /// The paths resolved against the config's folder and log_dir.
  std::string ImuPath() const;
  std::string MappingPath() const;
  std::string TagPath() const;  ///< "" if none
  std::string GnssPath() const;
};

/// An import config by name, dirs[i]/NAME/import.yaml for the first dir that has it, or by path
/// (an existing file). "" if neither.
std::string FindImportConfig(const std::string& name_or_path, const std::vector<std::string>& dirs);
/// The names of the import configs in the first of `dirs` that has any, sorted.
std::vector<std::string> ListImportConfigs(const std::vector<std::string>& dirs);

/// The log's own files the config names (IMU, tag, solution file) that do not exist, each as
/// "what: path"; empty when the log is there. A log that is not ours (docs/logs.md) may be
/// absent: a benchmark says so and skips it.
std::vector<std::string> MissingLogFiles(const ImportConfig& config);

/// Reads an import config (strict; every error names the file and line). Throws DataError.
ImportConfig ReadImportConfig(const std::string& path);

struct ImportReport {
  ImuCsvReport imu;
  GpstNs epoch_gpst = 0;  ///< GPST of the data set's t = 0
  /// With arrival timing: arrival - tick time over the rows (s): median (the shift applied),
  /// smallest and largest, and the stream bytes per file byte rule used ("\r\n" stripped or not).
  double arrival_median_s = 0.0, arrival_min_s = 0.0, arrival_max_s = 0.0;
  bool arrival_used = false, arrival_crlf_added = false;
  /// With regular stamps: the logged stamps' distance from the local lines (s): RMS and largest.
  bool regular_used = false;
  double regular_rms_s = 0.0, regular_max_s = 0.0;
  std::size_t gnss_read = 0, gnss_kept = 0;
  std::size_t gnss_before_imu = 0, gnss_after_imu = 0;  ///< dropped: outside the IMU's span
  std::size_t gnss_quality_dropped = 0, gnss_floored_pos = 0, gnss_floored_vel = 0;
  std::vector<std::pair<int, std::size_t>> gnss_quality_counts;  ///< every epoch read, by flag
  /// `velocity_latency_s: auto`: the estimate from the kept fixes, and the latency applied (s).
  bool velocity_latency_auto = false;
  VelocityLatencyEstimate velocity_latency;
  double velocity_latency_applied_s = 0.0;
  double gnss_median_step_s = 0.0;
  /// The first and the last GNSS epoch kept from the file (s on the data set's time base, the
  /// first possibly before t = 0): where a benchmark's outage schedule is laid
  /// (eval::ScheduleDropWindows), as published schedules count from the solution file's span.
  double gnss_first_s = 0.0, gnss_last_s = 0.0;
  /// The mean specific force over the levelling window in body axes (m/s^2) and its norm's
  /// difference from normal gravity there: a mounting check (an upright, level vehicle at rest
  /// reads about (0, 0, -g)).
  Eigen::Vector3d level_f_b = Eigen::Vector3d::Zero();
  double level_gravity_m_s2 = 0.0;
  /// `initial.yaw_deg: first_course`: the course found (deg from north), the time (s) of the
  /// first fix `course_distance_m` from the start, the time the antenna last was within 0.2 m of
  /// it (the set-off), and the forward velocity the IMU gained between the two (m/s: the integral
  /// of the forward specific force less its mean over the levelling window; negative: backwards,
  /// and the yaw is the course + 180 deg), against the mean speed since the set-off: a gain
  /// below 0.3 of it tells nothing (already moving at the start, or noise), and forwards is
  /// assumed (direction_known false).
  struct FirstCourse {
    bool used = false;
    double course_deg = 0.0, yaw_deg = 0.0;
    double t_s = 0.0, set_off_s = 0.0, imu_forward_m_s = 0.0, mean_speed_m_s = 0.0;
    bool backwards = false, direction_known = false;
  } first_course;
  std::vector<std::string> Lines() const;  ///< the report as text
};

/// Reads the log's files as the config says and builds the data set (model "real", no truth).
/// The import's record (sources, GPST epoch, offsets, mounting, counts) goes into
/// info.records under "import". Throws DataError.
Dataset ImportLog(const ImportConfig& config, ImportReport* report);

/// GPST (ns since the GPS epoch) as "YYYY-MM-DD hh:mm:ss.sss GPST (week W, SOW s)".
std::string FormatGpst(GpstNs t);

}  // namespace seanav::logs
