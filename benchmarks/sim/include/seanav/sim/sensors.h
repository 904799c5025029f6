// Sensor error synthesis for the simulator (docs/sensors.md). The estimators' own noise model,
// ImuNoiseParams, is core's (core/noise.h): here it is what the model-matched errors are drawn
// from.
//
// Model-matched mode: exactly the model the estimators assume, so NEES and bounds mean
// something:
//   w_meas(k) = w(k) + b_g(k) + n_g(k),   f_meas(k) = f(k) + b_a(k) + n_a(k)
//   n(k) ~ N(0, N^2 / dt)                 white, N the noise density (mean over the row's dt)
//   b(k) = b(k-1) + K sqrt(dt) xi(k)      random walk, K its density; b(0) ~ N(0, sigma_b^2)
//   GNSS: antenna position + N(0, diag(sigma_p^2)) in NED, velocity + N(0, diag(sigma_v^2)).
// Realistic mode adds the paper's error model (RealisticImuParams) and GNSS errors beyond white
// noise (GnssErrorParams).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "seanav/core/imu.h"
#include "seanav/core/noise.h"
#include "seanav/sim/random.h"

namespace seanav::sim {

/// A first-order Gauss-Markov process: steady-state sigma, correlation time tau (s); off if
/// sigma is 0.
struct GaussMarkovParams {
  double sigma = 0.0;
  double tau = 1.0;
};

/// The paper's sensor error model beyond the model-matched terms (docs/sensors.md), per axis:
///   f_meas = (I + dK_a) (f + N_a f + k_c f_z + b_a + v_a)
///   w_meas = (I + dK_g) (w + S_g f + b_g + v_g)
/// dK: scale-factor errors (diagonal), N: misalignment / cross-axis sensitivity (off-diagonal),
/// k_c: coupling of the body-z specific force f_z into the horizontal axes, S_g: gyro
/// g-sensitivity. The constant terms are drawn once per run from the sigmas below; the biases
/// b are turn-on + random walk (ImuNoiseParams) + Gauss-Markov + a flicker-like bias
/// instability; v is the white noise of ImuNoiseParams. Every term is off when its sigma is 0.
struct RealisticImuParams {
  double gyro_scale_sigma = 0.0;          ///< 1-sigma of each dK_g (dimensionless; 1e-6 = 1 ppm)
  double accel_scale_sigma = 0.0;         ///< 1-sigma of each dK_a
  double gyro_misalignment_sigma = 0.0;   ///< 1-sigma of each off-diagonal of N_g (rad)
  double accel_misalignment_sigma = 0.0;  ///< 1-sigma of each off-diagonal of N_a (rad)
  double accel_vertical_coupling_sigma =
      0.0;                                ///< 1-sigma of k_c for the x and y axes (dimensionless)
  double gyro_g_sensitivity_sigma = 0.0;  ///< 1-sigma of each element of S_g ((rad/s)/(m/s^2))
  GaussMarkovParams gyro_bias_gm;         ///< rad/s
  GaussMarkovParams accel_bias_gm;        ///< m/s^2
  /// Bias instability B (the Allan-deviation floor is 0.664 B): rad/s and m/s^2, made as a sum
  /// of Gauss-Markov terms with log-spaced correlation times in [flicker_tau_min, flicker_tau_max]
  /// (one Gauss-Markov bias alone gives a bump in the Allan curve, not a floor).
  double gyro_bias_instability = 0.0;
  double accel_bias_instability = 0.0;
  double flicker_tau_min = 2.0;     ///< s
  double flicker_tau_max = 2000.0;  ///< s
  double gyro_quantization = 0.0;   ///< LSB of the angle increment (rad), 0 = off
  double accel_quantization = 0.0;  ///< LSB of the velocity increment (m/s), 0 = off

  std::string Validate() const;
};

/// The realistic terms a scenario can switch off (imu.realistic_off): scale_factor,
/// misalignment, vertical_coupling, g_sensitivity, gauss_markov, bias_instability,
/// quantization; each names both sensors' terms of that kind.
const std::vector<std::string>& RealisticTermNames();
/// Sets the sigmas of the term `name` (RealisticTermNames) to zero in r; throws
/// std::invalid_argument naming the known terms for any other name.
void SwitchOffRealisticTerm(const std::string& name, RealisticImuParams* r);

/// A named IMU grade. `matched` holds the model-matched parameters, which are also what the
/// estimators are told (dataset.yaml) in both modes; `realistic` the further error terms.
struct ImuGrade {
  std::string name;
  std::string description;
  ImuNoiseParams matched;
  RealisticImuParams realistic;
};

/// Sum of first-order Gauss-Markov terms approximating a flicker (1/f) bias with Allan floor
/// 0.664 B between tau_min and tau_max: equal-sigma terms at correlation times spaced by
/// sqrt(10), sigma chosen from the closed-form Allan variance of a Gauss-Markov process so that
/// the mean Allan deviation over the band is 0.664 B.
class FlickerBias {
 public:
  FlickerBias() = default;
  FlickerBias(double B, double tau_min, double tau_max);
  /// One step of dt (s) for three independent axes.
  Eigen::Vector3d Step(double dt, Rng* rng);
  void Start(Rng* rng);  ///< draws the stationary initial values
  const Eigen::Vector3d& value() const { return value_; }
  /// The closed-form Allan deviation of the sum at averaging time T (s).
  double AllanDeviation(double T) const;

 private:
  std::vector<double> tau_;
  double sigma_ = 0.0;
  std::vector<Eigen::Vector3d> x_;
  Eigen::Vector3d value_ = Eigen::Vector3d::Zero();
};

/// Allan variance of a first-order Gauss-Markov process with steady-state sigma and time
/// constant tau at averaging time T: (q tau^2 / T) [1 - tau/(2T) (3 - 4 e^(-T/tau) + e^(-2T/tau))],
/// q = 2 sigma^2 / tau (IEEE Std 952-1997, Annex C; El-Sheimy et al. 2008, Eq. 19).
double GaussMarkovAllanVariance(double sigma, double tau, double T);

/// The bias instability a datasheet states for a bias made of the flicker-like terms of
/// instability B and a first-order Gauss-Markov term gm (rad/s or m/s^2): sqrt(B^2 + B_gm^2),
/// where B_gm reads the Gauss-Markov term's Allan bump as a floor, its peak over 0.664
/// (0.6174 sigma at T = 1.894 tau, so B_gm = 0.9298 sigma). Exactly B without the Gauss-Markov
/// term. What the simulator tells the estimators in realistic mode: their bias-instability
/// noise then covers the drift of both parts, as an Allan plot of the sensor would show it.
double StatedBiasInstability(double B, const GaussMarkovParams& gm);

/// Adds the realistic errors to perfect IMU rows, one row after another.
class RealisticImuErrors {
 public:
  RealisticImuErrors(const ImuNoiseParams& base, const RealisticImuParams& r, double dt,
                     std::uint64_t seed);
  ImuSample Apply(const ImuSample& perfect);

  /// Total bias terms b_g, b_a of the last row (turn-on + random walk + Gauss-Markov + flicker).
  Eigen::Vector3d gyro_bias() const;
  Eigen::Vector3d accel_bias() const;
  // The constant errors drawn for this run.
  Eigen::Vector3d gyro_scale, accel_scale;                ///< dK (dimensionless)
  Eigen::Matrix3d gyro_misalignment, accel_misalignment;  ///< N (off-diagonal, rad)
  Eigen::Vector3d accel_vertical_coupling;                ///< k_c (x, y; z is 0)
  Eigen::Matrix3d gyro_g_sensitivity;                     ///< S_g ((rad/s)/(m/s^2))

 private:
  ImuNoiseParams p_;
  RealisticImuParams r_;
  double dt_;
  Rng rng_;
  Eigen::Vector3d b_g_, b_a_, gm_g_, gm_a_;  // turn-on + random walk; Gauss-Markov
  FlickerBias flicker_g_, flicker_a_;
  Eigen::Vector3d q_res_theta_ = Eigen::Vector3d::Zero(), q_res_v_ = Eigen::Vector3d::Zero();
};

/// The errors the estimators' calibration states model, exactly as they model them
/// (core/imu_calibration.h; `--model calibration`, docs/sensors.md): the matched noise and bias
/// random walk, and the scale factors, cross-axis terms (gyro and accelerometer) and gyro
/// g-sensitivity drawn once per run from the realistic grade's sigmas,
///   f_meas = D_a (M_a f + b_a) + v_a,   w_meas = D_g (M_g w + S_g f + b_g) + v_g.
class CalibrationImuErrors {
 public:
  CalibrationImuErrors(const ImuNoiseParams& base, const RealisticImuParams& r, double dt,
                       std::uint64_t seed);
  ImuSample Apply(const ImuSample& perfect);
  const Eigen::Vector3d& gyro_bias() const { return b_g_; }   ///< rad/s, of the last row
  const Eigen::Vector3d& accel_bias() const { return b_a_; }  ///< m/s^2, of the last row
  // The constant errors drawn for this run.
  Eigen::Vector3d gyro_scale, accel_scale;                ///< dK (dimensionless)
  Eigen::Matrix3d gyro_misalignment, accel_misalignment;  ///< N (off-diagonal, rad)
  Eigen::Matrix3d gyro_g_sensitivity;                     ///< S_g ((rad/s)/(m/s^2))

 private:
  ImuNoiseParams p_;
  double dt_;
  Rng rng_;
  Eigen::Vector3d b_g_, b_a_;
};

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

/// An IMU fault injected into the measured rows (realistic mode only; scenario key imu_faults,
/// docs/sensors.md). Its window is the rows with start < t - t0 <= start + duration.
struct ImuFaultSpec {
  enum class Type {
    kGap,         ///< the rows are dropped (a data set with a hole in its IMU)
    kSaturation,  ///< the axis is clipped at +-range
    kStuck,       ///< the axis repeats the value of the window's first row
  };
  Type type = Type::kGap;
  int axis = -1;          ///< 0-2 gyro x, y, z; 3-5 accel x, y, z (-1 for a gap)
  double start = 0.0;     ///< s from the voyage's start
  double duration = 0.0;  ///< s, > 0
  double range = 0.0;     ///< saturation: rad/s (gyro) or m/s^2 (accel), > 0

  std::string Validate() const;
  /// "gap" / "saturation" / "stuck"; ParseImuFaultType throws std::invalid_argument otherwise.
  static const char* TypeName(Type t);
};
ImuFaultSpec::Type ParseImuFaultType(const std::string& name);
/// gyro_x .. accel_z -> 0..5; throws std::invalid_argument otherwise.
int ParseImuAxis(const std::string& name);

/// GNSS errors beyond white noise (realistic mode; outages apply in both modes).
struct GnssErrorParams {
  Eigen::Vector3d gm_sigma_pos =
      Eigen::Vector3d::Zero();  ///< Gauss-Markov position error N, E, D (m)
  double gm_tau_pos = 60.0;     ///< its correlation time (s)
  Eigen::Vector3d gm_sigma_vel = Eigen::Vector3d::Zero();  ///< Gauss-Markov velocity error (m/s)
  double gm_tau_vel = 10.0;                                ///< s
  double outlier_probability = 0.0;                        ///< per fix
  /// An outlier's extra position error, one of two shapes (not both):
  ///  - outlier_size > 0: N(0, outlier_size^2) per axis N, E, D (m; key outlier_size_m);
  ///  - outlier_range_max > 0: a 3D offset (N, E, D) of length uniform in
  ///    [outlier_range_min, outlier_range_max] (m) in a direction uniform on the sphere (key
  ///    outlier_range_m: [min, max]), so "off by 30-100 m" means exactly that.
  /// Drawn from their own random stream (kStreamGnssOutliers), so a scenario with outliers and
  /// one without give otherwise identical fixes for one seed.
  double outlier_size = 0.0;
  double outlier_range_min = 0.0;  ///< m
  double outlier_range_max = 0.0;  ///< m, 0 = the range is not used
  double latency = 0.0;            ///< s: a fix stamped t measures the antenna at t - latency
  /// Windows [start, end) in s from the voyage start without fixes (both modes).
  std::vector<std::pair<double, double>> outages;

  std::string Validate() const;
};

}  // namespace seanav::sim
