// How a simulated data set was made, beyond what the estimators are told: the record the
// simulator leaves in dataset.yaml (docs/dataset_format.md). Core keeps these sections verbatim
// (DatasetInfo::records) and never reads them, so no estimator depends on this type.
//  - `imu_realistic`: the realistic IMU error model's sigmas and, under `drawn`, the constant
//    errors drawn for this run (realistic mode only);
//  - `imu_faults`: the IMU faults injected (realistic mode, when the scenario has any);
//  - `gnss.errors`: GNSS errors beyond white noise (Gauss-Markov, outliers, latency) and the
//    outage windows (outages apply in both modes).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/state_layout.h"
#include "seanav/sim/sensors.h"

namespace seanav::sim {

/// The constant IMU errors drawn for one realistic run (RealisticImuErrors' members).
struct DrawnImuErrors {
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();               ///< dK_g (dimensionless)
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();              ///< dK_a (dimensionless)
  Eigen::Matrix3d gyro_misalignment = Eigen::Matrix3d::Zero();        ///< N_g (off-diagonal, rad)
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();       ///< N_a (off-diagonal, rad)
  Eigen::Vector3d accel_vertical_coupling = Eigen::Vector3d::Zero();  ///< k_c (x, y; z is 0)
  Eigen::Matrix3d gyro_g_sensitivity = Eigen::Matrix3d::Zero();       ///< S_g ((rad/s)/(m/s^2))
};

struct Provenance {
  bool has_realistic_imu = false;        ///< an `imu_realistic` section
  RealisticImuParams imu;                ///< the error model's sigmas
  DrawnImuErrors drawn;                  ///< the constant errors drawn for the run
  bool has_gnss_errors = false;          ///< a `gnss.errors` section
  GnssErrorParams gnss;                  ///< GNSS errors and outages
  std::vector<ImuFaultSpec> imu_faults;  ///< injected IMU faults (`imu_faults`; empty: none)
};

/// The drawn errors as the calibration elements of `layout` (its elements after the 15, in
/// state order, core/imu_calibration.h's convention): the truth the estimators' calibration
/// states estimate in `--model calibration`. (In realistic mode the model differs: the noise
/// inside the scale factor, k_c, and the gyro cross-axis terms drawn but not applied.)
/// lever_arm and time_offset, corrections to what the data set records, are zero: the simulator
/// records the true lever arm and stamps every sensor on the IMU's clock.
Eigen::VectorXd DrawnCalibration(const DrawnImuErrors& drawn, const StateLayout& layout);

/// Puts the provenance into info->records (replacing earlier records). `gnss.errors` is written
/// only when it has something in it (non-zero Gauss-Markov sigmas, outliers, latency or outages).
void RecordProvenance(const Provenance& p, DatasetInfo* info);

/// Reads the records back, strictly (every key present, values valid). Throws DataError naming
/// dataset.yaml and the line.
Provenance ReadProvenance(const DatasetInfo& info);

}  // namespace seanav::sim
