// IMU preintegration between two smoother states, in ECEF on the rotating Earth (or in the
// flat-Earth tangent plane), and the 15-element IMU residual the ImuFactor and an EKF share.
// Ceres-free. Derivation, Jacobians and the error budget: docs/preintegration.md.
//
// State (docs/conventions.md): r_e position (m, ECEF), v_e velocity w.r.t. the Earth in e (m/s),
// R_eb attitude, b_g gyro bias (rad/s), b_a accel bias (m/s^2). In flat-Earth mode e is the fixed
// NED tangent plane at the origin, positions are NED metres, the Earth does not rotate and
// gravity is constant.
//
// Frame trick. Let I be the inertial frame that coincides with e at t_i. In I the motion obeys
// dR_Ib/dt = R_Ib [w_b]x and dv_I/dt = R_Ib f_b + G_I(r) (G = gravitation), so
//   R_eb(j) = Exp(-w_ie T) R_eb(i) dR                                   (exact)
//   E (v_j + w_ie x r_j) = v_i + w_ie x r_i + R_i dv + int_0^T Exp(w_ie s) G_e(r_e(s)) ds
//   E r_j = r_i + (v_i + w_ie x r_i) T + R_i dp + int_0^T (T - s) Exp(w_ie s) G_e(r_e(s)) ds
// with E = Exp(w_ie T) and dR, dv, dp the body-frame deltas of Forster et al. (IEEE T-RO 2017,
// "On-Manifold Preintegration for Real-Time Visual-Inertial Odometry"), integrated here with
// per-sample exact constant-rate kernels. Only the gravitation
// integrals are approximate: G_e is interpolated linearly in time between G_e(r_i) and G_e(r_j),
// and the rotation Exp(w_ie s) is integrated in closed form (error ~ T^3/12 |grad G| |a_e|,
// 2e-7 m/s for T = 1 s and 1 m/s^2 of acceleration; docs/preintegration.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "seanav/core/earth_model.h"
#include "seanav/core/error_state.h"
#include "seanav/core/imu.h"
#include "seanav/core/imu_calibration.h"
#include "seanav/core/state.h"
#include "seanav/core/state_layout.h"
#include "seanav/core/time.h"

namespace seanav {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix96d = Eigen::Matrix<double, 9, 6>;

/// How the IMU residual's Jacobians get the gravitation gradient dG/dr (full model only).
enum class GravityGradient {
  kJ2,  ///< analytic point mass + J2: ~1e-10 1/s^2 (3e-5 relative) off the normal field, free
  kNumerical,  ///< central differences (10 m) of the exact normal field: 6 more evaluations (~1.5
               ///< us)
};

struct PreintegrationOptions {
  /// Gyro white noise (angle random walk) density, rad/s/sqrt(Hz) (= rad/sqrt(s)).
  double gyro_noise_density = 1e-4;
  /// Accelerometer white noise (velocity random walk) density, m/s^2/sqrt(Hz) (= m/s/sqrt(s)).
  double accel_noise_density = 1e-3;
  /// Gyro bias random walk density, rad/s^2/sqrt(Hz).
  double gyro_bias_rw_density = 1e-6;
  /// Accelerometer bias random walk density, m/s^3/sqrt(Hz).
  double accel_bias_rw_density = 1e-5;
  /// Bias change from the linearization point beyond which Corrected() re-integrates the stored
  /// increments instead of the first-order correction: gyro (rad/s, infinity norm).
  double gyro_bias_reintegration_threshold = 1e-3;
  /// Same for the accelerometer bias (m/s^2, infinity norm).
  double accel_bias_reintegration_threshold = 5e-2;
  /// Gravitation gradient in the residual Jacobians; the residual itself is the same either way.
  GravityGradient gravity_gradient = GravityGradient::kJ2;
  /// Full WGS-84 (default: ECEF states, Earth rotation, normal gravity) or flat Earth.
  EarthModelOptions earth;
  /// Earth rotation in the preintegration (full model; no effect in flat-Earth mode). false is
  /// an ablation, the model of preintegration papers that ignore it (Forster et al. 2017): the
  /// ECEF frame is taken as inertial over each interval (no Earth-rotation kernels: E = I,
  /// Jl = I, Gamma2 = I/2, Gamma3 = I/3, w_ie = 0, so no Coriolis or centrifugal terms from the
  /// frame's rotation), and gravity is gravitation plus centrifugal, the normal gravity
  /// g = G - w_ie x (w_ie x r) with gradient dG/dr - W W (W = [w_ie]x), so that a vessel at rest
  /// is still consistent to first order (its sensed specific force balances g). What it costs:
  /// the gyros still sense the Earth rate, taken for the vessel's own turn (w_ie T, 7.3e-5 rad
  /// per second of interval), and the Earth's turn of g is lost (|w_ie x g| T^2 / 2, 2.5e-4 m/s
  /// for 1 s at 45 deg); docs/preintegration.md, "Ablation: no Earth rotation".
  bool earth_rotation = true;
  /// Calibration states (docs/conventions.md, "Calibration blocks"): the increments are corrected
  /// by core/imu_calibration.h's model at the calibration's linearization point, and the deltas
  /// carry first-order Jacobians in its elements (layout.dim() - 15 of them, state order) as in
  /// the biases. The default, the 15 alone, is the plain bias correction; blocks that are no IMU
  /// term (lever_arm, time_offset) get zero columns.
  StateLayout calibration;
  /// Per calibration element: the change from the linearization point beyond which
  /// Linearization re-integrates (in the element's unit); empty: never.
  Eigen::VectorXd calibration_reintegration_threshold;

  /// Empty if valid, else what is wrong.
  std::string Validate() const;
};

/// Rotation, velocity and position deltas over the interval, in the body frame b(i) at its start
/// (gravity-free: the integrals of the measured motion only).
struct DeltaRvp {
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();  ///< R_b(i) b(j)
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();      ///< m/s
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();      ///< m
};

/// The preintegrated deltas at one bias linearization point, with their first-order bias
/// Jacobians. Tangent of dR on the right: dR(b) ~= dR Exp(J_R_bg (b_g - bias.gyro)).
struct PreintegratedDeltas {
  TimeNs dt = 0;                                     ///< ns, total interval
  ImuBias bias;                                      ///< linearization point
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();  ///< R_b(i) b(j)
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();      ///< m/s, in b(i), gravity-free
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();      ///< m, in b(i), gravity-free
  /// Rows [dphi (right tangent of dR), dv, dp], columns [b_g, b_a].
  Matrix96d J_bias = Matrix96d::Zero();
  /// The calibration's linearization point (PreintegrationOptions::calibration's elements after
  /// the 15; empty without) and the deltas' Jacobian in it: rows as J_bias, a column per element.
  Eigen::VectorXd calibration;
  Eigen::Matrix<double, 9, Eigen::Dynamic> J_calibration;

  /// First-order correction to the bias b (the bias update of Forster et al. 2017):
  /// dR Exp(J_R_bg db_g), dv + J_v_bg db_g + J_v_ba db_a, dp likewise; the calibration at its
  /// linearization point.
  DeltaRvp Corrected(const ImuBias& b) const;
  /// The same to the bias b and the calibration c (J_calibration dc added to each tangent).
  DeltaRvp Corrected(const ImuBias& b, const Eigen::VectorXd& c) const;
};

/// Accumulates IMU increments between two states.
class Preintegrator {
 public:
  /// Throws std::invalid_argument if the options are invalid. The calibration's linearization
  /// point starts at zero.
  explicit Preintegrator(const PreintegrationOptions& options, const ImuBias& bias = {});

  /// Forgets all increments; starts again at a new bias linearization point.
  void Reset(const ImuBias& bias);
  /// The same with a calibration linearization point (calibration_size() elements). Throws
  /// std::invalid_argument for the wrong size.
  void Reset(const ImuBias& bias, const Eigen::VectorXd& calibration);
  /// Adds one interval of raw (not bias-corrected) increments. Throws std::invalid_argument
  /// for dt <= 0.
  void Integrate(const ImuIncrement& inc);
  /// The same, with white noise on top of the options' densities for this interval: variance
  /// densities per body axis, gyro_q in (rad/s)^2/Hz and accel_q in (m/s^2)^2/Hz (the
  /// unmodelled errors', core/noise.h UnmodelledImuNoise). Kept for re-integration.
  void Integrate(const ImuIncrement& inc, const Eigen::Vector3d& gyro_q,
                 const Eigen::Vector3d& accel_q);
  /// Re-integrates the stored increments at a new bias linearization point (covariance too).
  void Relinearize(const ImuBias& bias);
  /// The same at a new bias and calibration linearization point.
  void Relinearize(const ImuBias& bias, const Eigen::VectorXd& calibration);

  /// The deltas to correct to the bias estimate b: the stored ones when b is within the
  /// re-integration thresholds of their linearization point, else the stored increments
  /// re-integrated at b (its linearization point is then b itself). Sets *reintegrated if given.
  PreintegratedDeltas Linearization(const ImuBias& b, bool* reintegrated = nullptr) const;
  /// Bias-corrected deltas for the estimate b: Linearization(b).Corrected(b), i.e. first order
  /// within the thresholds and re-integrated beyond them.
  DeltaRvp Corrected(const ImuBias& b, bool* reintegrated = nullptr) const {
    return Linearization(b, reintegrated).Corrected(b);
  }
  /// Linearization for a bias and a calibration estimate: re-integrated at (b, c) when either
  /// is beyond its thresholds.
  PreintegratedDeltas Linearization(const ImuBias& b, const Eigen::VectorXd& c,
                                    bool* reintegrated = nullptr) const;
  /// Calibration elements (PreintegrationOptions::calibration.dim() - 15).
  int calibration_size() const { return n_cal_; }

  const PreintegratedDeltas& deltas() const { return d_; }
  /// Covariance of [dphi, dv, dp] (rad, m/s, m) from the white-noise densities.
  const Matrix9d& covariance() const { return cov_; }
  /// 15x15 covariance of the IMU residual [rotation, velocity, position, b_g change, b_a
  /// change]: covariance() and the bias random walks over dt, densities^2 * dt.
  Matrix15d ResidualCovariance() const;
  double dt_s() const { return NsToSeconds(d_.dt); }
  const std::vector<ImuIncrement>& increments() const { return incs_; }
  const PreintegrationOptions& options() const { return options_; }
  bool flat() const { return options_.earth.flat_earth; }
  /// Flat-Earth gravity in n (m/s^2); zero vector in the full model.
  const Eigen::Vector3d& flat_gravity() const { return flat_g_; }

 private:
  using Extra = Eigen::Matrix<double, 6, 1>;  ///< [gyro_q; accel_q]
  void Step(const ImuIncrement& inc, PreintegratedDeltas* d, Matrix9d* cov,
            const Extra* extra = nullptr) const;
  void Restep(PreintegratedDeltas* d, Matrix9d* cov) const;  ///< every stored increment
  PreintegrationOptions options_;
  PreintegratedDeltas d_;
  Matrix9d cov_ = Matrix9d::Zero();
  std::vector<ImuIncrement> incs_;
  std::vector<Extra> extra_;  ///< per increment once any has extra noise, else empty
  int n_cal_ = 0;             ///< calibration elements
  bool imu_cal_ = false;      ///< an IMU block among them: corrected by core/imu_calibration.h
  Eigen::Vector3d flat_g_ = Eigen::Vector3d::Zero();
};

/// Gravitation G (gravity plus the centrifugal term w_ie x (w_ie x r)) in e (m/s^2) at the ECEF
/// point r (m), from the exact normal gravity; optionally its gradient dG/dr (1/s^2), from the
/// J2 field (kJ2: within ~1e-10 1/s^2 of the normal field's, used only in Jacobians) or by
/// central differences of the exact field (kNumerical).
Eigen::Vector3d GravitationEcef(const Eigen::Vector3d& r, Eigen::Matrix3d* dG_dr = nullptr,
                                GravityGradient method = GravityGradient::kJ2);

/// Jacobians of the IMU residual with respect to the tangent of each state, columns
/// [dr (m), dtheta (rad, right perturbation of q_eb), dv (m/s), db_g, db_a].
struct ImuResidualJacobians {
  Matrix15d J_i = Matrix15d::Zero();
  Matrix15d J_j = Matrix15d::Zero();
};

/// The 15-element IMU residual (unwhitened): [rotation (rad), velocity (m/s, in b(i)), position
/// (m, in b(i)), b_g(j) - b_g(i), b_a(j) - b_a(i)], zero when state j follows state i with the
/// deltas corrected for bias b(i) (docs/preintegration.md). The deltas are `deltas` corrected to
/// first order from their linearization point to b(i): pass pim.Linearization(s_i.bias), or
/// pim.deltas() to stay first order everywhere (smooth, what a solver's cost function wants).
Vector15d ImuResidual(const Preintegrator& pim, const PreintegratedDeltas& deltas,
                      const ImuState& s_i, const ImuState& s_j,
                      ImuResidualJacobians* jacobians = nullptr);

/// The same with calibration states: the deltas corrected to first order to s_i's bias and the
/// calibration estimate c (pim.calibration_size() elements), and, if J_calibration is given, the
/// residual's Jacobian in c (15 rows, a column per element; zero in the bias-change rows).
Vector15d ImuResidual(const Preintegrator& pim, const PreintegratedDeltas& deltas,
                      const ImuState& s_i, const ImuState& s_j, const Eigen::VectorXd& c,
                      ImuResidualJacobians* jacobians,
                      Eigen::Matrix<double, 15, Eigen::Dynamic>* J_calibration);

/// Convenience: ImuResidual with pim.Linearization(s_i.bias).
Vector15d ImuResidual(const Preintegrator& pim, const ImuState& s_i, const ImuState& s_j,
                      ImuResidualJacobians* jacobians = nullptr);

/// State j predicted from state i (biases kept): the residual of (s_i, prediction) is zero up
/// to the fixed-point iteration on G(r_j) (contraction ~ |grad G| T^2 / 6 per iteration, 3
/// iterations). For an EKF's propagation.
ImuState PredictState(const Preintegrator& pim, const ImuState& s_i);

}  // namespace seanav
