// Aiding from the platform's motion, the same for every estimator (docs/measurements.md,
// "Stationary updates", "Non-holonomic constraint"): the rows of the kinds zero_velocity,
// zero_angular_rate and nonholonomic (core/motion_constraints.h) that a data set implies, made
// once from its IMU and GNSS rows. ScheduleMeasurements (solvers/eskf.h) adds them to the data
// set's own measurements, so the filters update with them and the smoothers make factors of
// them through the one generic path; no estimator treats them specially.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/stationarity.h"
#include "seanav/solvers/options.h"

namespace seanav {

struct AidingOptions {
  /// Stationary updates at the rest windows DetectRest finds (core/stationarity.h): a ZUPT
  /// (zero_velocity, sigma `zero_velocity_sigma`) and a ZARU (zero_angular_rate: the window's
  /// mean gyro reading, with the variance of that mean, at least the gyro white noise's over the
  /// window) at each window's end.
  bool zero_velocity = true;
  bool zero_angular_rate = true;
  /// m/s per axis: a vehicle at rest still rocks as people move in it, or a moored hull in a
  /// flat calm with its lines (about 1 cm/s).
  double zero_velocity_sigma = 0.02;
  /// The detector's window and thresholds. The thresholds and imu_only are the platform's
  /// (StationarityOptions::ForPlatform) unless set.
  double rest_window = 1.0;                    ///< s
  std::optional<double> rest_gyro_threshold;   ///< rad/s
  std::optional<double> rest_accel_threshold;  ///< m/s^2
  double rest_gnss_speed = 0.1;                ///< m/s
  std::optional<bool> rest_imu_only;
  /// Non-holonomic constraint (a wheeled land vehicle; refused for a vessel): a row every
  /// 1 / nonholonomic_rate s where the body's turn rate (the IMU rows' mean over the interval) is
  /// below nonholonomic_max_rate, sigma nonholonomic_sigma on the lateral and vertical velocity
  /// of the IMU.
  bool nonholonomic = false;
  double nonholonomic_sigma = 0.1;      ///< m/s
  double nonholonomic_rate = 4.0;       ///< Hz
  double nonholonomic_max_rate = 0.35;  ///< rad/s (20 deg/s: beyond it a tyre may slip)

  /// The detector's options for a data set of this platform.
  StationarityOptions Stationarity(Platform p) const;
  std::string Validate() const;
};

/// Binds the options (seanav-run --set, --list); the filter and the smoothers share them.
void BindAidingOptions(AidingOptions* o, OptionTable* t);

/// The aiding rows of a data set: one series per kind switched on that has rows (zero_velocity
/// and zero_angular_rate at the rest windows, nonholonomic; rows stamped at their time of
/// validity, latency 0), and the still and rest windows found (may be null). Throws
/// std::invalid_argument for invalid options or a nonholonomic constraint asked of a vessel.
std::vector<MeasurementSeries> AidingSeries(const Dataset& d, const AidingOptions& o,
                                            std::vector<RestWindow>* rest = nullptr);

}  // namespace seanav
