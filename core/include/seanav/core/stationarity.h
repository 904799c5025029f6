// Stationarity from the IMU's own signals and the GNSS speed (docs/measurements.md,
// "Stationary updates"): the windows in which the platform is at rest, for the zero-velocity
// (ZUPT) and zero-angular-rate (ZARU) measurements every estimator may take there
// (solvers/aiding.h).
//
// The test, per window of `window_s` (1 s) of IMU rows ending at t:
//  - the rows are averaged over blocks of `block_s` (0.1 s). A car's engine and road shake the
//    IMU at 20-40 Hz with several deg/s and tenths of m/s^2 even when it stands (the drive log:
//    2.7 deg/s rms about its pitch axis at idle); the block means keep the motion the platform
//    makes as a whole and drop that vibration;
//  - sigma_w, the norm of the per-axis standard deviations of the block means of the gyro
//    rates over the window, must not exceed gyro_threshold_rad_s, and sigma_f, the same of the
//    specific force, accel_threshold_m_s2 (each at least 3 sqrt(3) N / sqrt(block_s), three
//    times what the IMU's own white noise N (the data set's) gives them). A turn, a start or a
//    stop moves both;
//  - the mean velocity of the GNSS fixes valid in the window (or of the last one before it, up
//    to gnss_max_age_s old) must have a speed (3-D) of at most gnss_speed_threshold_m_s for the
//    window to be at rest: a vehicle creeping smoothly, or a ship under way or gathering way in
//    a flat calm, looks at rest to an IMU alone, and the GNSS tells. Without such a fix (an
//    outage) the window is at rest on the IMU's word only if imu_only;
//  - the windows before and after it must be at rest too: at the ends of a stay the platform
//    already creeps more slowly than the GNSS resolves.
//
// A window the IMU finds calm whose mean GNSS speed lies within max(gnss_speed_threshold_m_s,
// 4 sigma / sqrt(n)) (n fixes of velocity sigma at most sigma), so that the GNSS cannot tell it
// from rest (a mean at rest exceeds 4 of its sigmas in 3-D with probability 1e-3), is `still`
// without being at rest: too little is known of its velocity for a ZUPT, but its motion
// carries no heading information either (the filter holds its heading there; solvers/eskf.h).
// Rest windows are still.
//
// A vessel at anchor or moored is stationary only in the mean: waves heave, roll and pitch it
// by centimetres to metres. Its velocity is then not zero at any instant, and a ZUPT would be
// wrong. The vessel defaults (ForPlatform) accept only a flat calm: the block-mean rates and
// forces of a moored hull in sea state 1 already exceed them. They never trust the IMU alone,
// since a ship at constant speed in a calm is as still to its IMU as a moored one.
#pragma once

#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/imu.h"
#include "seanav/core/time.h"

namespace seanav {

struct StationarityOptions {
  double window_s = 1.0;  ///< s: the test's window, and the spacing of the rest windows
  double block_s = 0.1;   ///< s: the rows are averaged over blocks this long first
  double gyro_threshold_rad_s = 0.01;     ///< rad/s: largest sigma_w at rest (land: 0.57 deg/s)
  double accel_threshold_m_s2 = 0.2;      ///< m/s^2: largest sigma_f at rest
  double gnss_speed_threshold_m_s = 0.1;  ///< m/s: largest GNSS speed (3-D) at rest
  double gnss_max_age_s = 1.0;  ///< s: a fix this old before the window still speaks for it
  /// Take the IMU's word alone where no GNSS fix speaks for the window (in an outage).
  bool imu_only = true;

  /// The defaults for a platform: land (above); vessel: gyro_threshold 0.002 rad/s, accel
  /// 0.02 m/s^2, imu_only false (a flat calm only, and never without GNSS); unknown: the land
  /// thresholds with imu_only false.
  static StationarityOptions ForPlatform(Platform p);
  std::string Validate() const;  ///< empty if valid
};

/// One window judged still or at rest: (t_start, t_end], with the mean raw gyro rate over its
/// rows (the ZARU's measurement: the bias plus the Earth rate) and the variance of that mean per
/// axis (the rows' variance over their number, rad^2/s^2).
struct RestWindow {
  TimeNs t_start = 0, t_end = 0;
  bool rest = false;  ///< at rest (else only still: the GNSS cannot rule out a slow motion)
  Eigen::Vector3d mean_w_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d var_mean_w_b = Eigen::Vector3d::Zero();
  int rows = 0;
  double sigma_w = 0.0, sigma_f = 0.0;  ///< the test's statistics (rad/s, m/s^2)
  bool gnss_confirmed = false;          ///< a GNSS fix spoke for it (else the IMU alone)
};

/// The still and rest windows of a data set: consecutive windows of `window_s` from its initial
/// time, each tested as above; windows that straddle an IMU gap (a step longer than 3 x the data
/// set's interval) are neither. Throws std::invalid_argument for invalid options.
std::vector<RestWindow> DetectRest(const Dataset& d, const StationarityOptions& o);

}  // namespace seanav
