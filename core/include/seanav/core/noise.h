// What the estimators are told about their sensors' errors and their start: the IMU noise model
// they assume (docs/conventions.md, "Sensor models") and the 1-sigma of the initial estimate's
// errors. Data sets carry both (dataset.yaml `imu` and `initial`); the simulator draws its
// model-matched errors from the same parameters.
#pragma once

#include <Eigen/Core>
#include <string>

#include "seanav/core/earth.h"

namespace seanav {

/// The estimators' IMU error model: white noise and bias random walks, plus the turn-on bias
/// sigma (the bias prior). Measured = true + bias + white noise; db/dt = white.
struct ImuNoiseParams {
  double gyro_noise = 0.0;     ///< gyro white noise density (ARW), rad/s/sqrt(Hz) = rad/sqrt(s)
  double accel_noise = 0.0;    ///< accel white noise density (VRW), m/s^2/sqrt(Hz) = m/s/sqrt(s)
  double gyro_bias_rw = 0.0;   ///< gyro bias random-walk density, rad/s/sqrt(s) = rad/s^2/sqrt(Hz)
  double accel_bias_rw = 0.0;  ///< accel bias random-walk density, m/s^2/sqrt(s) = m/s^3/sqrt(Hz)
  double gyro_bias_sigma = 0.0;   ///< 1-sigma turn-on gyro bias per axis (rad/s): the prior sigma
  double accel_bias_sigma = 0.0;  ///< 1-sigma turn-on accel bias per axis (m/s^2): the prior sigma

  std::string Validate() const;  ///< empty if valid (all finite and >= 0)
};

/// 1-sigma of the IMU errors the estimators' model (ImuNoiseParams) leaves out: what a
/// datasheet states beyond white noise and bias random walk (dataset.yaml `imu.unmodelled`,
/// optional; all 0 if absent, as in a model-matched data set). The filter maps them to process
/// noise and to its bias prior (FilterOptions::unmodelled_noise; docs/estimators.md, "Honest
/// noise"); estimating them as states is later work. The error model they describe is that of
/// docs/sensors.md: w_meas = (I + dK_g + N_g) w + S_g f + ..., f_meas = (I + dK_a + N_a) f +
/// k_c f_z + ...
struct ImuUnmodelledErrors {
  double gyro_scale = 0.0;          ///< each scale-factor error dK (dimensionless; 1e-6 = 1 ppm)
  double accel_scale = 0.0;         ///< dimensionless
  double gyro_misalignment = 0.0;   ///< each cross-axis term of N (rad)
  double accel_misalignment = 0.0;  ///< rad
  double accel_vertical_coupling = 0.0;  ///< k_c: f_z into x and y (dimensionless)
  double gyro_g_sensitivity = 0.0;       ///< each element of S_g ((rad/s)/(m/s^2))
  double gyro_bias_instability = 0.0;    ///< B (rad/s): the Allan-deviation floor is 0.664 B
  double accel_bias_instability = 0.0;   ///< B (m/s^2)

  bool IsZero() const;
  std::string Validate() const;  ///< empty if valid (all finite and >= 0)
};

/// The unmodelled errors as white noise on top of the IMU's own (docs/estimators.md, "Honest
/// noise"), the one formula of the filter and the smoothers' preintegration. At the body rate
/// w_b (rad/s) and the kinematic specific force a_b = f_b + C_bn g_n (m/s^2: gravity's part,
/// constant while level, goes into the bias prior, UnmodelledBiasPrior), each error's variance
/// at that motion times `correlation_time` (s): per body axis, variance densities of the gyro,
/// (rad/s)^2/Hz, and the accelerometer, (m/s^2)^2/Hz.
void UnmodelledImuNoise(const ImuUnmodelledErrors& u, const Eigen::Vector3d& w_b,
                        const Eigen::Vector3d& a_b, double correlation_time,
                        Eigen::Vector3d* gyro_q, Eigen::Vector3d* accel_q);
/// The part of the unmodelled errors that is a bias while the vessel is level, at gravity g
/// (m/s^2, its magnitude): gyro g-sensitivity times g on every axis, accelerometer misalignment
/// and vertical coupling times g on x and y, scale factor times g on z. Adds those variances,
/// (rad/s)^2 and (m/s^2)^2 per axis, to the bias blocks of an initial covariance in the filter's
/// error-state order (core/error_state.h).
void UnmodelledBiasPrior(const ImuUnmodelledErrors& u, double g, Eigen::Matrix<double, 15, 15>* P0);

/// 1-sigma of the initial estimate's errors (position, velocity, attitude), in the filter's
/// error-state convention (docs/conventions.md, "Error states").
struct InitialSigmas {
  Eigen::Vector3d pos = Eigen::Vector3d(2.0, 2.0, 3.0);  ///< m, north, east, down
  Eigen::Vector3d vel = Eigen::Vector3d(0.1, 0.1, 0.1);  ///< m/s, north, east, down
  /// rad, the components of phi_n (north, east, down; docs/conventions.md): about roll and
  /// pitch for the first two, yaw for the last.
  Eigen::Vector3d att = Eigen::Vector3d(0.5, 0.5, 2.0) * earth::kDegToRad;
};

}  // namespace seanav
