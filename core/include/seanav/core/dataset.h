// The seanav data set: a folder with dataset.yaml and imu.csv, gnss.csv, (for simulated data)
// truth.csv and one <kind>.csv per further measurement series. Format in
// docs/dataset_format.md. Everything every estimator reads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/imu.h"
#include "seanav/core/measurement.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/noise.h"
#include "seanav/core/state.h"
#include "seanav/core/time.h"

namespace seanav {

/// The GNSS receiver as the data set describes it: rate, antenna lever arm and nominal
/// (model-matched) sigmas. Each fix carries its own sigmas as well.
struct GnssSetup {
  double rate_hz = 1.0;      ///< fix rate (Hz)
  double time_offset = 0.0;  ///< s, first fix at t0 + time_offset + 1/rate; in [0, 1/rate)
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();        ///< antenna from the IMU, in b (m)
  Eigen::Vector3d sigma_pos = Eigen::Vector3d(2.5, 2.5, 4.0);   ///< position noise N, E, D (m)
  bool velocity = true;                                         ///< fixes also carry velocity
  Eigen::Vector3d sigma_vel = Eigen::Vector3d(0.1, 0.1, 0.15);  ///< velocity noise N, E, D (m/s)
  /// s: a fix stamped t measured the antenna at t - latency (dataset.yaml gnss.latency_s,
  /// optional, 0 if absent). Estimators take the fix at that time of validity.
  double latency = 0.0;
  /// s: the velocities' own latency where it differs from the positions' (dataset.yaml
  /// gnss.velocity_latency_s, optional; absent: `latency`). A velocity the receiver derives
  /// from consecutive epochs (position or carrier-phase differences, or a filter's velocity
  /// state) is the mean over the interval before its stamp, valid half an interval earlier:
  /// the drive log's 4 Hz RTKLIB velocities lag its positions by 0.125 s (docs/logs.md).
  std::optional<double> velocity_latency;
  /// The latency the velocities are taken at: velocity_latency if given, else latency.
  double VelocityLatency() const { return velocity_latency.value_or(latency); }
  /// gnss.csv carries the correlations of each fix's errors (dataset.yaml gnss.correlations,
  /// optional, false if absent): full covariances, as RTKLIB's solutions give them.
  bool correlations = false;
  /// gnss.csv carries each fix's quality flag (dataset.yaml gnss.quality, optional, false if
  /// absent): RTKLIB's Q, 1 fixed, 2 float, 5 single (GnssFix::quality). The estimators do not
  /// read it (each fix's sigmas already say what it is worth); scoring may (eval/dropped.h).
  bool quality = false;
  /// The part of each fix's sigma that is correlated in time, as a first-order Gauss-Markov
  /// error of these sigmas (N, E, D) and correlation times (dataset.yaml gnss.correlated,
  /// optional; zero if absent, when the errors are white). The filter takes a correlated error
  /// as carrying less information than a white one (docs/estimators.md, "Honest noise").
  Eigen::Vector3d correlated_sigma_pos = Eigen::Vector3d::Zero();  ///< m
  double correlated_tau_pos = 0.0;                                 ///< s
  Eigen::Vector3d correlated_sigma_vel = Eigen::Vector3d::Zero();  ///< m/s
  double correlated_tau_vel = 0.0;                                 ///< s

  std::string Validate() const;  ///< empty if valid
};

/// One GNSS fix of the antenna.
struct GnssFix {
  TimeNs t = 0;
  earth::Geodetic pos;                                  ///< antenna lat, lon (rad), h (m)
  Eigen::Vector3d sigma_pos = Eigen::Vector3d::Zero();  ///< 1-sigma N, E, D (m)
  bool has_velocity = false;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();        ///< antenna velocity N, E, D (m/s)
  Eigen::Vector3d sigma_vel = Eigen::Vector3d::Zero();  ///< 1-sigma (m/s)
  /// Correlation coefficients of the position errors, NE, ED, DN (0 unless
  /// GnssSetup::correlations), and of the velocity errors.
  Eigen::Vector3d corr_pos = Eigen::Vector3d::Zero();
  Eigen::Vector3d corr_vel = Eigen::Vector3d::Zero();
  /// The solution's quality flag (RTKLIB's Q: 1 fixed, 2 float, 5 single ...), 0 if not known.
  int quality = 0;

  /// The full covariances, NED (m^2, (m/s)^2), from the sigmas and correlations.
  Eigen::Matrix3d PositionCovariance() const;
  Eigen::Matrix3d VelocityCovariance() const;
};

/// The true state at one time (simulated data sets).
struct TruthRecord {
  TimeNs t = 0;
  earth::Geodetic pos;                            ///< IMU lat, lon (rad), h (m)
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  ///< gyro bias in the IMU row ending at t (rad/s)
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();  ///< accel bias (m/s^2)
  earth::Geodetic antenna;                        ///< antenna lat, lon (rad), h (m)
};

/// The initial estimate handed to every estimator, and the 1-sigma of its errors.
struct InitialEstimate {
  TimeNs t = 0;
  earth::Geodetic pos;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  InitialSigmas sigma;                                  ///< position, velocity, attitude
  Eigen::Vector3d sigma_b_g = Eigen::Vector3d::Zero();  ///< rad/s
  Eigen::Vector3d sigma_b_a = Eigen::Vector3d::Zero();  ///< m/s^2
};

/// A section of dataset.yaml kept verbatim (DatasetInfo::records).
struct DatasetRecord {
  std::string path;  ///< where it sits: one of DatasetRecordPaths() ("imu_realistic", "import")
  std::string yaml;  ///< its YAML text (a mapping)
  int line = 0;      ///< 1-based line where it starts in DatasetInfo::source (0: made in memory)
};

/// The places in dataset.yaml that hold records: top-level `imu_realistic` and `gnss.errors` (the
/// simulator's), and top-level `import` (seanav-import's record of a real log: logs/import.h).
const std::vector<std::string>& DatasetRecordPaths();

/// What carries the sensors (dataset.yaml `platform`, optional): measurement kinds that hold
/// only for one (the non-holonomic constraint of a wheeled vehicle) refuse the others, and the
/// stationarity detector's defaults depend on it (solvers/aiding.h).
enum class Platform {
  kUnknown,  ///< not stated (absent)
  kVessel,   ///< a ship or boat: moves with the waves even when moored (the simulator's voyages)
  kLand,     ///< a wheeled land vehicle (car, truck): no sideways or vertical slip in the body
};
/// "unknown", "vessel", "land"; and back (nullopt for other text).
std::string PlatformName(Platform p);
std::optional<Platform> PlatformFromName(const std::string& name);

struct DatasetInfo {
  std::string name;
  std::string scenario;  ///< scenario name ("" for a real log)
  std::string description;
  std::string model;  ///< "matched", "realistic", or "real"
  std::string imu_grade;
  Platform platform = Platform::kUnknown;  ///< what carries the sensors
  std::uint64_t seed = 0;
  EarthModelOptions earth;  ///< the Earth model the data were made in / should be processed in
  double imu_rate_hz = 100.0;
  ImuNoiseParams imu_noise;            ///< the estimators' IMU noise parameters
  ImuUnmodelledErrors imu_unmodelled;  ///< IMU errors outside that model (0 if not stated)
  GnssSetup gnss;                      ///< rate, lever arm and nominal sigmas
  double truth_rate_hz = 0.0;          ///< 0 if no truth
  InitialEstimate initial;
  /// Sections of dataset.yaml that core keeps verbatim and never reads: the simulator's record
  /// of how the data were made (realistic error model, the errors drawn, GNSS errors and
  /// outages; sim/provenance.h reads and writes them), or the importer's record of a real log
  /// (its files, GPST epoch, offsets and mounting; logs/import.h). The estimators do not see
  /// them.
  std::vector<DatasetRecord> records;
  /// The dataset.yaml this was read from ("" if made in memory), for error messages.
  std::string source;
};

/// A series of measurements of one registered kind beyond GNSS (core/measurement.h): dataset.yaml
/// `measurements`, one CSV per series (docs/dataset_format.md).
struct MeasurementSeries {
  std::string kind;  ///< a registered measurement kind
  /// Its CSV, relative to the data set folder. Empty: WriteDataset names it "<kind>.csv", or
  /// "<kind>_2.csv", ... when another series has that name (ReadDataset always fills it in).
  std::string file;
  MeasurementParams params;  ///< the model's parameters (e.g. a mounting offset), may be empty
  double latency = 0.0;      ///< s: a row stamped t measured the state at t - latency
  /// The rows, t the stamp (ns, strictly increasing), z in the kind's components, R full.
  std::vector<Measurement> rows;
};

/// The CSV columns of a series of this kind: t_s, then one per component (its name, with
/// unit), sigma_<component> (the square roots of R's diagonal), and for dim > 1
/// corr_<component a>_<component b> (the correlation coefficients, a before b).
std::vector<std::string> SeriesColumns(const MeasurementKindInfo& kind);

struct Dataset {
  DatasetInfo info;
  std::vector<ImuSample> imu;  ///< rows: mean rate and specific force over (t - dt, t]
  std::vector<GnssFix> gnss;
  std::vector<TruthRecord> truth;         ///< empty for real logs
  std::vector<MeasurementSeries> series;  ///< further measurement kinds, if any

  /// The initial estimate as a NavState in info.earth's position convention.
  NavState InitialNavState() const;
};

/// The initial nominal state of a data set in the processing Earth model (which may differ from
/// the data set's: the paper's EKF processes a WGS-84 data set in flat Earth), and its
/// error-state covariance in the filter's convention: diag of the initial sigmas squared.
void InitialFromDataset(const Dataset& d, const EarthModelOptions& processing_earth,
                        NominalState* x, ErrorCovariance* P0);

/// Writes dir/dataset.yaml, imu.csv, gnss.csv, truth.csv (if there is a truth) and each series'
/// CSV. Creates the directory. Throws DataError.
void WriteDataset(const Dataset& d, const std::string& dir);

/// Reads a data set, checking every line (column count, numbers, finite, times strictly
/// increasing) and that the row counts match dataset.yaml. Throws DataError naming file, line
/// and column.
Dataset ReadDataset(const std::string& dir);

/// Column names of the files (the header lines).
const std::vector<std::string>& ImuColumns();
/// gnss.csv's columns: with `correlations`, corr_ne, corr_ed, corr_dn after the position sigmas
/// and corr_vne, corr_ved, corr_vdn after the velocity sigmas; with `quality`, a last column
/// `quality` (an integer flag).
std::vector<std::string> GnssColumns(bool with_velocity, bool correlations = false,
                                     bool quality = false);
const std::vector<std::string>& TruthColumns();

}  // namespace seanav
