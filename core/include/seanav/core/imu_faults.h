// IMU faults found in the rows alone (docs/sensors.md, "IMU faults"): gaps (rows missing),
// saturated axes (clipped at the sensor's range) and stuck axes (one value repeated). Reads only
// core's ImuSample, so the estimators, seanav-run and the benchmarks list the same faults.
//
//  - gap: a step t_k - t_(k-1) longer than gap_factor x the nominal interval (the first row's
//    step is taken from the data set's start); the samples missing are round(step / nominal) - 1.
//  - saturated: a run of at least saturation_min_rows rows where one axis is bit-identical and at
//    the sensor's range (|value| >= range), or, where the range is not given (0), at that axis'
//    largest or smallest value over the whole data.
//  - stuck: a run of at least stuck_min_rows rows where one axis is bit-identical while another
//    axis of the same row varies (so a data set whose rows are all equal, as a perfect IMU at
//    rest gives, is not a fault), and the value is not a saturation.
//
// A real IMU's noise changes every axis at every row, far above the 1e-16 relative resolution
// of a double: two consecutive bit-identical values are already unusual, ten are a fault.
// Quantized outputs repeat their last value when the signal moves less than one LSB per row,
// so for a coarse IMU at rest raise stuck_min_rows.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "seanav/core/imu.h"
#include "seanav/core/time.h"

namespace seanav {

struct ImuFaultOptions {
  /// ns: the rows' nominal interval; 0 = the median step of the rows (default 0).
  TimeNs nominal_interval = 0;
  double gap_factor = 3.0;      ///< a step longer than this x the nominal interval is a gap (> 1)
  int stuck_min_rows = 10;      ///< shortest run of one repeated value that is a stuck axis (>= 2)
  int saturation_min_rows = 3;  ///< shortest run at the range or extreme that is saturation (>= 1)
  double gyro_range = 0.0;      ///< rad/s: the gyros' range, 0 = not known (use each extreme)
  double accel_range = 0.0;     ///< m/s^2: the accelerometers' range, 0 = not known

  std::string Validate() const;  ///< empty if valid
};

enum class ImuFaultType { kGap, kSaturated, kStuck };

/// One fault. Axes: 0-2 the gyros x, y, z; 3-5 the accelerometers x, y, z (-1 for a gap).
struct ImuFault {
  ImuFaultType type = ImuFaultType::kGap;
  int axis = -1;
  /// gap: the last time before it (the previous row, or the start) and the first row after it;
  /// a run: its first and last rows' times.
  TimeNs start = 0, end = 0;
  std::size_t row = 0;   ///< index of the row after the gap, or of the run's first row
  std::size_t rows = 0;  ///< gap: the samples missing; a run: the rows in it
  double value = 0.0;    ///< a run: the repeated value (rad/s or m/s^2); a gap: 0
};

struct ImuFaultReport {
  TimeNs nominal_interval = 0;   ///< ns, as used (given or the median step)
  std::vector<ImuFault> faults;  ///< in the order of their first row; gaps before runs on a tie
  std::size_t Count(ImuFaultType type) const;
};

/// Lists the faults of `rows` (times increasing), the first row's step taken from `t_start` (the
/// data set's initial time; pass rows[0].t - nominal when unknown). Throws std::invalid_argument
/// for invalid options or times that do not increase.
ImuFaultReport DetectImuFaults(const std::vector<ImuSample>& rows, TimeNs t_start,
                               const ImuFaultOptions& options = {});

/// How the estimators cross an IMU gap (docs/estimators.md, "IMU gaps"): a row whose interval
/// is longer than `factor` x the data set's nominal interval is a gap. Its mean rate and
/// specific force (all the row says of the gap) are held over it, in steps of the nominal
/// interval, and the motion they miss adds white noise of variance density sigma^2 T over the
/// gap's length T: the attitude and velocity variances grow by (sigma_w T)^2 and (sigma_f T)^2
/// by its end, as they would for a rate and force error sigma held over the gap.
struct ImuGapOptions {
  double factor = 3.0;  ///< > 1
  /// rad/s: the rate the held row misses, 1-sigma per axis (a vessel's roll and pitch in waves
  /// reach a few deg/s: 0.05 rad/s = 2.9 deg/s)
  double rate_sigma = 0.05;
  double specific_force_sigma = 0.5;  ///< m/s^2: the same for the specific force

  std::string Validate() const;  ///< empty if valid
};

/// The pieces to propagate one row's increment in: {inc} if it is no gap, else steps of
/// `nominal` ns holding the row's rates, the last one the remainder.
std::vector<ImuIncrement> SplitImuGap(const ImuIncrement& inc, TimeNs nominal,
                                      const ImuGapOptions& o);
/// The gap noise's variance densities for a gap of T s: {gyro (rad/s)^2/Hz, accel (m/s^2)^2/Hz}.
inline std::pair<double, double> ImuGapNoise(double T, const ImuGapOptions& o) {
  return {o.rate_sigma * o.rate_sigma * T, o.specific_force_sigma * o.specific_force_sigma * T};
}

/// "gap" / "saturated" / "stuck".
const char* ImuFaultName(ImuFaultType type);
/// "gyro_x" ... "accel_z" for axes 0-5, "-" otherwise.
const char* ImuAxisName(int axis);
/// One line for a report: kind, axis, times (s from `t0`), rows and value with its unit.
std::string FormatImuFault(const ImuFault& f, TimeNs t0);

}  // namespace seanav
