// The seanav data set: a folder with dataset.yaml and imu.csv, gnss.csv and (for simulated
// data) truth.csv. Format in docs/dataset_format.md. Everything every estimator reads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/imu.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/scenario.h"
#include "seanav/core/sensors.h"
#include "seanav/core/time.h"

namespace seanav {

/// One GNSS fix of the antenna.
struct GnssFix {
  TimeNs t = 0;
  earth::Geodetic pos;                                  ///< antenna lat, lon (rad), h (m)
  Eigen::Vector3d sigma_pos = Eigen::Vector3d::Zero();  ///< 1-sigma N, E, D (m)
  bool has_velocity = false;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();        ///< antenna velocity N, E, D (m/s)
  Eigen::Vector3d sigma_vel = Eigen::Vector3d::Zero();  ///< 1-sigma (m/s)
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

struct DatasetInfo {
  std::string name;
  std::string scenario;  ///< scenario name ("" for a real log)
  std::string description;
  std::string model;  ///< "matched", "realistic", or "real"
  std::string imu_grade;
  std::uint64_t seed = 0;
  EarthModelOptions earth;  ///< the Earth model the data were made in / should be processed in
  double imu_rate_hz = 100.0;
  ImuNoiseParams imu_noise;    ///< the estimators' IMU noise parameters
  GnssParams gnss;             ///< rate, lever arm and nominal sigmas
  double truth_rate_hz = 0.0;  ///< 0 if no truth
  InitialEstimate initial;
  /// Realistic mode: the error model's parameters and the constant errors drawn for this run,
  /// for the record (the estimators are told only imu_noise). The GNSS error parameters are in
  /// gnss.errors.
  bool has_realistic = false;
  RealisticImuParams imu_realistic;
  struct DrawnErrors {
    Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero(), accel_scale = Eigen::Vector3d::Zero();
    Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero(),
                    accel_misalignment = Eigen::Matrix3d::Zero();
    Eigen::Vector3d accel_vertical_coupling = Eigen::Vector3d::Zero();
    Eigen::Matrix3d gyro_g_sensitivity = Eigen::Matrix3d::Zero();
  } imu_drawn;
};

struct Dataset {
  DatasetInfo info;
  std::vector<ImuSample> imu;  ///< rows: mean rate and specific force over (t - dt, t]
  std::vector<GnssFix> gnss;
  std::vector<TruthRecord> truth;  ///< empty for real logs

  /// The initial estimate as a NavState in info.earth's position convention.
  NavState InitialNavState() const;
};

/// Writes dir/dataset.yaml, imu.csv, gnss.csv and truth.csv (if there is a truth). Creates the
/// directory. Throws DataError.
void WriteDataset(const Dataset& d, const std::string& dir);

/// Reads a data set, checking every line (column count, numbers, finite, times strictly
/// increasing) and that the row counts match dataset.yaml. Throws DataError naming file, line
/// and column.
Dataset ReadDataset(const std::string& dir);

/// Column names of the files (the header lines).
const std::vector<std::string>& ImuColumns();
const std::vector<std::string>& GnssColumns(bool with_velocity);
const std::vector<std::string>& TruthColumns();

}  // namespace seanav
