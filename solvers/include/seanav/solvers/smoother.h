// The factor-graph smoothers and the Cramer-Rao bound (docs/smoothers.md).
//
// The voyage as nonlinear least squares: one state (core/state.h ImuState: p_w, q_wb, v_w, b_g,
// b_a in the world frame) at the initial time, at every measurement epoch and, inside a gap of
// the measurements, every key_interval; consecutive states linked by an ImuFactor over the IMU
// rows between them (split at the state times, as the filter splits them at fix times); each
// measurement a MeasurementFactor through its kind's one model (the filter's); a PriorFactor on
// the first state from the data set's initial estimate and sigmas and its IMU section's bias
// sigmas, mapped by core's FilterCovarianceToTangent. The factors are those of seanav::factors;
// the measurements are the filter's (ScheduleMeasurements), so filter and smoother see the same
// data.
//
//  - `batch`: one problem over the whole voyage, started from the `rts` solution and solved by
//    Levenberg-Marquardt with sparse normal Cholesky. Marginal covariances of every state from
//    the block-tridiagonal information at the solution (RunBatch). With IMU calibration blocks
//    (CommonOptions::calibration) one static parameter block of their elements for the voyage,
//    read by every IMU and measurement factor; the information is then bordered by it.
//  - `window`: the fixed-lag smoother. Each epoch adds a state predicted by the IMU, checks each
//    new measurement against the window's prediction (chi-square), solves a few iterations warm
//    started, and when the window spans more than `window` seconds marginalizes the oldest state
//    by a Schur complement into a MarginalizationFactor on the next (RunWindow). Outputs the
//    lagged estimate of each state as it leaves (`epochs`) and the estimate of the newest state
//    at each epoch (`online`).
//  - `crlb`: the posterior Cramer-Rao bound (Tichavsky et al. 1998) from the Fisher information
//    of the same factors at the true states and biases: smoothing, filtering and lag bounds
//    (RunCrlb; `bounds`).
// Covariances are in the filter's error-state convention (core/error_state.h), from our own
// factorization of the information.
#pragma once

#include <string>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/solvers/common_options.h"
#include "seanav/solvers/options.h"

namespace seanav {

/// The smoothers' options; what they share with the filter is CommonOptions'
/// (solvers/common_options.h). The honest noise (unmodelled_noise) enters the preintegration
/// (core's UnmodelledImuNoise at each increment's rate and force), the bias random walk and the
/// bias prior; the re-acquisition rule's when (reacquire_*) is `window`'s. The gate
/// (gate_probability): `window` tests each measurement against the window's prediction; `batch`
/// against the rts start, then against its own solution (the measurement's R plus the state's
/// covariance): a measurement the second test clears is taken back, one it refuses left out, and
/// the batch solves again.
struct SmootherOptions : CommonOptions {
  /// s: the fixed-lag window (`window`, and the lag bound of `crlb`): a state leaves when the
  /// newest is more than this after it. 10 s at 1 Hz GNSS holds 11 states.
  double window = 10.0;
  /// Robust loss on the measurement factors: none, huber or cauchy, with its scale in whitened
  /// units (sigmas of the residual's norm).
  enum class Loss { kNone, kHuber, kCauchy };
  Loss loss = Loss::kNone;
  double loss_scale = 3.0;
  /// Solver iterations per epoch (`window`) and for the whole voyage (`batch`). The window
  /// solves all its states again at every epoch, so each state gets one iteration per epoch it
  /// spends there (11 at 10 s and 1 Hz): on coastal one per epoch gave the same lagged estimates
  /// as three to 0.002 sigma, at 0.95 ms per epoch against 1.39 (bench_smoothers, docs).
  int window_iterations = 1;
  int batch_iterations = 50;
  /// A solve stops when an iteration changes the cost by less than this fraction (Ceres'
  /// function tolerance; its gradient and parameter tolerances are set far below it). Below
  /// about 1e-12 the cost's own rounding (1e-8 on an hour's cost of 1e4) makes iterations that
  /// only fail.
  double function_tolerance = 1e-10;
  /// The window's linear solver (measured in bench_smoothers, docs/smoothers.md).
  enum class LinearSolver { kSparseNormalCholesky, kDenseNormalCholesky, kDenseQr };
  LinearSolver window_linear_solver = LinearSolver::kSparseNormalCholesky;
  /// ImuFactor::Relinearize policy: a factor's preintegration is redone at its first state's
  /// bias estimate when that has moved from the linearization point by more than these (infinity
  /// norm); below them the first-order bias correction is used. Defaults: the preintegration's
  /// own re-integration thresholds.
  double relinearize_gyro_bias = 1e-3;   ///< rad/s
  double relinearize_accel_bias = 5e-2;  ///< m/s^2
  /// The same for the calibration elements (`batch`'s static blocks), as a fraction of each
  /// element's prior sigma. The increments' dependence on a scale factor or misalignment is
  /// nearly linear (second order is the term squared, 1e-6 for 1000 ppm), so half a prior sigma
  /// leaves the first-order correction far below the noise.
  double relinearize_calibration = 0.5;
  /// Where an IMU factor is first integrated (and its whitening computed, which re-integration
  /// keeps): at its first state's bias estimate when it is made (the rts solution for batch, the
  /// window's estimate for window), or at the data set's initial bias estimate for every factor
  /// (then, without re-integration, window and batch pose the same problem).
  bool imu_bias_at_initial = false;
  /// Earth rotation in the IMU preintegration (PreintegrationOptions::earth_rotation): false is
  /// the ablation that takes ECEF as inertial over each IMU factor, with gravity including its
  /// centrifugal part, as preintegration papers that ignore the Earth's rotation do. Reaches the
  /// IMU factors and their predictions (PredictState); batch's rts start, the measurement models
  /// (the GNSS velocity's lever-arm rate) and the dense output's mechanization keep the Earth's
  /// rotation. No effect in flat-Earth mode.
  bool earth_rotation = true;
  /// `window`: the factors of the oldest state other than its marginalization prior take their
  /// Jacobians of that state's blocks at the prior's linearization point (first-estimate
  /// Jacobians), so that the prior and they agree on what is observable; false re-linearizes them
  /// at every iteration (plain).
  bool first_estimate_jacobians = false;
  bool dense_output = false;  ///< also output the state at every IMU row (from the smoothed states)

  std::string Validate() const;
};

/// Binds every option to `table` (seanav-run --set, --list).
void BindSmootherOptions(SmootherOptions* o, OptionTable* table);

/// What a batch solve did (for tests and the log).
struct BatchReport {
  int iterations = 0;
  int relinearizations = 0;        ///< IMU factors re-integrated at a moved bias
  double initial_cost = 0.0;       ///< 1/2 |r|^2 at the rts start
  double final_cost = 0.0;         ///< at the solution
  int num_residuals = 0;           ///< m
  int num_tangent_parameters = 0;  ///< n (15 per state)
  bool usable = true;              ///< Ceres' IsSolutionUsable
  int refused = 0;                 ///< measurements the gate left out (gate_probability)
  double start_seconds = 0.0;      ///< wall time of the rts start
  /// The chain (the IMU rows split at the states), the states, preintegration and the problem.
  double setup_seconds = 0.0;
  double solve_seconds = 0.0, covariance_seconds = 0.0;
};

/// What a window run did, per epoch (for the speed benchmark and the log).
struct WindowReport {
  std::vector<double> epoch_seconds;  ///< wall time per epoch: solve, marginalization, covariance
  std::vector<double> solve_seconds, marginalization_seconds, covariance_seconds,
      preintegration_seconds;
  int max_states = 0;           ///< largest number of states in the window
  int max_residual_blocks = 0;  ///< and of residual blocks in its problem
  int unusable_solves = 0;
  /// Solves whose Gauss-Newton step raised the cost (refused), retried with Ceres' cautious
  /// trust region (1e4) and up to 10 iterations: a poor linearization, as at a cold start.
  int cautious_solves = 0;
  int relinearizations = 0;
  int rejected = 0;         ///< measurements refused by the chi-square check
  double final_cost = 0.0;  ///< of the last solve (the window's problem, prior included)
};

/// `batch`. Throws std::invalid_argument for unusable input.
Trajectory RunBatch(const Dataset& d, const SmootherOptions& o, BatchReport* report = nullptr);
/// `window`.
Trajectory RunWindow(const Dataset& d, const SmootherOptions& o, WindowReport* report = nullptr);
/// `crlb`: needs the data set's truth at every state time (throws std::invalid_argument naming
/// the first state time without one).
Trajectory RunCrlb(const Dataset& d, const SmootherOptions& o);

}  // namespace seanav
