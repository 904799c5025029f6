// Sensor error models for the simulator (docs/sensors.md).
//
// Model-matched mode: exactly the model the estimators assume, so NEES and bounds mean
// something:
//   w_meas(k) = w(k) + b_g(k) + n_g(k),   f_meas(k) = f(k) + b_a(k) + n_a(k)
//   n(k) ~ N(0, N^2 / dt)                 white, N the noise density (mean over the row's dt)
//   b(k) = b(k-1) + K sqrt(dt) xi(k)      random walk, K its density; b(0) ~ N(0, sigma_b^2)
//   GNSS: antenna position + N(0, diag(sigma_p^2)) in NED, velocity + N(0, diag(sigma_v^2)).
// The realistic mode (the paper's error model: scale factors, misalignment, g-sensitivity,
// Gauss-Markov biases, correlated GNSS errors, outages) is a separate issue and not built yet.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "seanav/core/imu.h"
#include "seanav/core/random.h"

namespace seanav {

/// Model-matched IMU error parameters; these are also the estimators' noise options.
struct ImuNoiseParams {
  double gyro_noise = 0.0;        ///< gyro white noise density (ARW), rad/s/sqrt(Hz) = rad/sqrt(s)
  double accel_noise = 0.0;       ///< accel white noise density (VRW), m/s^2/sqrt(Hz) = m/s/sqrt(s)
  double gyro_bias_rw = 0.0;      ///< gyro bias random-walk density, rad/s/sqrt(s) = rad/s^2/sqrt(Hz)
  double accel_bias_rw = 0.0;     ///< accel bias random-walk density, m/s^2/sqrt(s) = m/s^3/sqrt(Hz)
  double gyro_bias_sigma = 0.0;   ///< 1-sigma turn-on gyro bias per axis (rad/s): the prior sigma
  double accel_bias_sigma = 0.0;  ///< 1-sigma turn-on accel bias per axis (m/s^2): the prior sigma

  std::string Validate() const;  ///< empty if valid (all finite and >= 0)
};

/// A named IMU grade. `matched` holds the model-matched parameters.
struct ImuGrade {
  std::string name;
  std::string description;
  ImuNoiseParams matched;
};

/// The presets: "perfect" (no errors) and "industrial". Throws std::invalid_argument naming
/// the known presets for an unknown name.
ImuGrade ImuGradePreset(const std::string& name);
std::vector<std::string> ImuGradeNames();

/// Adds model-matched errors to perfect IMU rows, one row after another.
class MatchedImuErrors {
 public:
  /// dt: the row interval (s); the turn-on biases are drawn here from the generator.
  MatchedImuErrors(const ImuNoiseParams& p, double dt, std::uint64_t seed);

  /// The measured row for a perfect one: first advances the biases by one random-walk step.
  ImuSample Apply(const ImuSample& perfect);

  const Eigen::Vector3d& gyro_bias() const { return b_g_; }   ///< rad/s, of the last row
  const Eigen::Vector3d& accel_bias() const { return b_a_; }  ///< m/s^2, of the last row

 private:
  ImuNoiseParams p_;
  double dt_;
  Rng rng_;
  Eigen::Vector3d b_g_, b_a_;
};

/// GNSS receiver set-up and model-matched white errors.
struct GnssParams {
  double rate_hz = 1.0;          ///< fix rate (Hz)
  double time_offset = 0.0;      ///< s, first fix at t0 + time_offset + 1/rate; in [0, 1/rate)
  Eigen::Vector3d lever_arm_b = Eigen::Vector3d::Zero();  ///< antenna from the IMU, in b (m)
  Eigen::Vector3d sigma_pos = Eigen::Vector3d(2.5, 2.5, 4.0);  ///< position noise N, E, D (m)
  bool velocity = true;          ///< also output velocity
  Eigen::Vector3d sigma_vel = Eigen::Vector3d(0.1, 0.1, 0.15);  ///< velocity noise N, E, D (m/s)

  std::string Validate() const;
};

}  // namespace seanav
