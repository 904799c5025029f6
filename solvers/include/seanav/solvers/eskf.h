// The error-state Kalman filter engine behind `eskf`, `paper_ekf` and `ins` (docs/estimators.md).
//
// Nominal state: NavState (position, v_n, q_nb) plus gyro and accel biases, propagated by the one
// strapdown mechanization (core/mechanization.h) with bias-corrected increments. Error state:
// the 15 elements of docs/conventions.md (dp_n, dv_n, phi_n, db_g, db_a; true minus estimate),
// closed loop: after each update the error is injected into the nominal state and reset to 0.
//
// Error dynamics (Groves 2013, Eqs. 14.64-14.66, rewritten for NED-metre position errors and
// our sign convention; the global sign flip of his estimate-minus-truth errors leaves F
// unchanged):
//   phi'  = -[w_in]x phi + F_phi_v dv + F_phi_p dp - C_nb db_g - C_nb n_g
//   dv'   = -[f_n]x phi + F_vv dv + F_vp dp - C_nb db_a - C_nb n_a
//   dp'   = dv                      (terms of order v/R ~ 1e-6 /s neglected)
//   db'   = random walk
// with F_phi_v = -d w_en / d v, F_phi_p = -d(w_ie + w_en)/dp, F_vv = -[2 w_ie + w_en]x +
// [v]x d w_en/dv, F_vp = [v]x d(2 w_ie + w_en)/dp + the vertical gravity gradient 2 g / R.
// In flat-Earth mode all rate and gradient terms vanish.
//
// Calibration states (FilterOptions::calibration; docs/estimators.md, "Calibration states"): the
// error state is then the 15 followed by the blocks of core/state_layout.h, the IMU's rows are
// corrected by core/imu_calibration.h's model with the current estimates, and the blocks'
// columns of F are that model's first-order Jacobian rotated into n,
//   phi' += C_nb d(w_c) / d(cal),   dv' += C_nb d(f_c) / d(cal),
// accumulated at the IMU rate over each covariance sub-interval (so the turn of C_nb and the
// motion inside it are taken, not their means); the bias columns then come from the same
// Jacobian (-C_nb M^-1 rather than -C_nb). A block is a random constant or a Gauss-Markov
// process (F = -1 / tau, Qc = 2 sigma^2 / tau on its elements); its error is true minus
// estimate and the injection adds it. With no block the filter is the 15-state one.
//
// Covariance propagation runs over sub-intervals of at most `covariance_interval` (default
// 0.1 s) with the mean specific force of the sub-interval, Phi = I + F T + (F T)^2 / 2 and
// Q = Qc T + (F Qc + Qc F^T) T^2/2 + F Qc F^T T^3/3 (second-order Van Loan expansion); the IMU
// rate then costs only the mechanization. tests/solvers/eskf_test.cc shows it matches per-sample
// propagation.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/imu_calibration.h"
#include "seanav/core/imu_faults.h"
#include "seanav/core/measurement.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/noise.h"
#include "seanav/core/state.h"
#include "seanav/core/state_layout.h"
#include "seanav/solvers/common_options.h"
#include "seanav/solvers/options.h"
#include "seanav/solvers/schedule.h"

namespace seanav {

/// The filter's options; what it shares with the smoothers is CommonOptions'
/// (solvers/common_options.h).
struct FilterOptions : CommonOptions {
  /// Mechanization (its earth field is replaced by the data set's unless force_flat_earth).
  MechanizationOptions mechanization;
  /// Process in flat-Earth NED at the data set's origin whatever the data set says (the paper's
  /// EKF has no Earth rate).
  bool force_flat_earth = false;
  /// Take the IMU noise from the data set (true) or from `noise`.
  bool noise_from_dataset = true;
  ImuNoiseParams noise;
  /// Longest covariance sub-interval (s); 0 = propagate the covariance at every IMU sample.
  double covariance_interval = 0.1;
  /// Second-order Phi and Van Loan Q (true); false: Phi = I + F dt, Q = Qc dt (the textbook
  /// first-order form the paper uses).
  bool second_order = true;
  /// At rest the heading is unobservable, but the EKF, linearized at estimates that move with
  /// every update, finds information on it that is not there: on a simulated car parked for
  /// 60 s with a consumer IMU (model-matched), the yaw sigma fell from 10 to 6 deg while the
  /// error grew to 14 deg rms (NEES 5.8). With this on, every update inside a still window
  /// (DetectRest) leaves the heading (phi_n's down component) as a consider state: its gain row
  /// is zero (Schmidt 1966), the covariance updated in Joseph form, so neither the heading nor
  /// its variance moves on measurements that cannot see it (docs/estimators.md, "At rest").
  bool hold_heading_at_rest = true;
  /// Joseph-form covariance update (true) or P = (I - K H) P (false, the paper's).
  bool joseph = true;
  /// Re-acquisition (docs/estimators.md, "Re-acquisition"): after reacquire_after consecutive
  /// rejected measurements of one kind, within reacquire_span, whose innovations agree among
  /// themselves (a straight line in time fits them, by a chi-square test at
  /// reacquire_probability with R alone), the navigation covariance (position, velocity,
  /// attitude) is scaled until the newest innovation is typical (NIS = its dof) and that
  /// measurement is applied; when a run may do so is CommonOptions' (reacquire_gap,
  /// reacquire_lockout). An isolated outlier never starts it: any accepted measurement of the
  /// kind ends the run.
  double reacquire_span = 10.0;          ///< s: the run's first and last measurement at most
  double reacquire_probability = 0.999;  ///< of the run's consistency test
  /// rad: re-acquisition scales the position and velocity covariance, never the attitude's,
  /// unless no growth of position and velocity explains the innovation (a kind that sees the
  /// attitude alone); then the attitude's grows too, to no sigma beyond this (or its own, if
  /// larger): 5 deg.
  double reacquire_attitude_sigma = 5.0 * M_PI / 180.0;
  /// The unmodelled errors (taken from the data set by RunFilter).
  ImuUnmodelledErrors unmodelled;
  bool updates = true;        ///< false: dead reckoning (the `ins` estimator), covariance only
  bool dense_output = false;  ///< also output the nominal state at every IMU row
  /// Record what the RTS smoother needs (predicted and updated states and covariances and the
  /// transition over each interval). The record also holds a key epoch (no measurement) every
  /// key_interval inside a gap of the measurements, as the smoothers place their key states: the
  /// RTS pass then smooths the gap from both sides at those epochs (the output epochs stay the
  /// measurement epochs; the key epochs reach the dense output).
  bool record_for_smoother = false;

  std::string Validate() const;
};

/// Per-epoch record for the RTS smoother. Epoch k: the state predicted from epoch k-1's
/// update, its covariance, the transition Phi over (t_{k-1}, t_k], and the update.
/// The matrices are of the filter's state (its layout's dim; 15 without calibration blocks), the
/// calibration vectors its calibration elements (empty without).
struct SmootherEpoch {
  bool key = false;  ///< a key epoch inside a gap of the measurements (no update; not output)
  NominalState predicted, updated;
  Eigen::VectorXd calibration_predicted, calibration_updated;
  Eigen::MatrixXd P_predicted, P_updated;
  Eigen::MatrixXd Phi;  ///< from the updated k-1 to the predicted k
};

/// The filter, usable as a stream: Propagate each IMU increment, Update with each measurement
/// at its time of validity (the caller splits the IMU step there, as RunFilter does).
class ErrorStateFilter {
 public:
  /// `earth`: the Earth model of the processing. P0: the covariance of the state's layout
  /// (LayoutOf(options): 15 x 15 without calibration blocks); `calibration_sigma`: the prior
  /// 1-sigma of each calibration element (the Gauss-Markov processes' steady state; ignored for
  /// random constants), empty without blocks. The calibration estimates start at zero. Throws
  /// std::invalid_argument for invalid options or sizes.
  ErrorStateFilter(const FilterOptions& options, const EarthModelOptions& earth,
                   const NominalState& initial, const Eigen::MatrixXd& P0,
                   const Eigen::VectorXd& calibration_sigma = Eigen::VectorXd());

  /// Propagates over one increment (raw, not bias-corrected). `row_dt` (s): the interval of
  /// the IMU row `inc` is a part of, over which its rates are averaged; their white noise in
  /// the next update's context is density^2 / row_dt (SetInputNoise). 0: inc's own interval
  /// (a whole row). A caller that splits a row at a measurement time passes the row's.
  void Propagate(const ImuIncrement& inc, double row_dt = 0.0);
  /// Brings the covariance to the current time (done before every update).
  void FlushCovariance();
  /// Extra white noise on the gyros and accelerometers from now on (variance densities per
  /// axis, (rad/s)^2/Hz and (m/s^2)^2/Hz; 0, 0 ends it), and a new start of the mechanization's
  /// coning and sculling history: an IMU gap's (ImuGapNoise). Flushes the covariance first.
  void SetGapNoise(double gyro_q, double accel_q);

  /// The generic measurement update, for a model of any kind (core/measurement.h):
  ///   y = z (-) h(x), H = dh/ddx (the model's FilterInnovation), S = H P H^T + R,
  ///   a chi-square gate of y.size() dof (gate_probability), K = P H^T S^-1, dx = K y,
  ///   P = (I - K H) P (I - K H)^T + K R K^T (Joseph) or (I - K H) P, then the closed-loop
  ///   injection and reset of dx.
  /// m.t must be the filter's time. Returns the innovation record (rejected if gated).
  /// R_gain (optional, same size as m.R): the covariance the gain and the covariance update use
  /// instead of m.R, where a measurement carries less information than its error variance says
  /// (a correlated error); the gate and the NIS keep m.R.
  /// may_reacquire: false for measurements of the platform's motion (stationary updates, the
  /// non-holonomic constraint), which a refused run means was wrong, not locked out.
  /// on_sensor_clock: the measurement is stamped on the sensor's clock, so the time_offset block
  /// applies (core/measurement_calibration.h); false for the aiding rows, on the IMU's.
  Innovation Update(const MeasurementModel& model, const Measurement& m,
                    const Eigen::MatrixXd* R_gain = nullptr, bool may_reacquire = true,
                    bool on_sensor_clock = true);
  /// The context a measurement now sees: C_nw and the Earth rate at the current state, and the
  /// gyro rate and specific force of the last propagated increment with the bias estimate that
  /// was removed from them.
  MeasurementContext Context() const;
  /// While on, updates leave the heading (phi_n's down component) untouched: its gain row is
  /// zero and the covariance is updated in Joseph form (FilterOptions::hold_heading_at_rest).
  void HoldHeading(bool on) { hold_heading_ = on; }

  const NominalState& state() const { return x_; }
  /// The error state's layout: the 15, then the calibration blocks.
  const StateLayout& layout() const { return layout_; }
  /// The calibration estimates (layout().dim() - 15 elements, in state order).
  const Eigen::VectorXd& calibration() const { return calibration_; }
  /// Sets them (a calibration known from an earlier run, say); the covariance is left as it is.
  /// Throws std::invalid_argument for a vector of the wrong size.
  void SetCalibration(const Eigen::VectorXd& calibration);
  /// The covariance of the whole error state (layout().dim() square); its top-left 15 x 15 is
  /// the navigation and bias block.
  const Eigen::MatrixXd& P() const { return P_; }
  /// Transition accumulated since the last call to ResetTransition (for the smoother).
  const Eigen::MatrixXd& transition() const { return Phi_acc_; }
  void ResetTransition() {
    Phi_acc_.setIdentity();
    scale_since_reset_ = 1.0;
    D_since_reset_.setOnes();
  }
  /// The product of the re-acquisition scalings of the covariance since the last
  /// ResetTransition (1 if none), and the diagonal D of the scaling P -> D P D they make.
  double covariance_scale() const { return scale_since_reset_; }
  const Eigen::VectorXd& covariance_scaling() const { return D_since_reset_; }
  const EarthModel& earth() const { return ins_.earth(); }
  /// The continuous error dynamics F at the current position and velocity for a specific force
  /// f_n (m/s^2) and attitude C_nb.
  ErrorCovariance ErrorDynamics(const Eigen::Vector3d& f_n, const Eigen::Matrix3d& C_nb) const;

 private:
  template <int M>
  void UpdateWith(const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                  const Eigen::MatrixXd* R_gain, bool gate, Innovation* in);
  void Apply(const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
             const Eigen::MatrixXd* R_gain, bool gate, Innovation* in);
  /// After a rejection: records it in the kind's run and, if the rule fires, re-acquires.
  void Reacquire(const Eigen::VectorXd& y, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                 const Eigen::MatrixXd* R_gain, Innovation* in);
  /// The unmodelled errors' process noise over a sub-interval of mean body rate w_b (rad/s),
  /// specific force f_b (m/s^2) and attitude C_nb, as a continuous density (added to Qc).
  Matrix15d UnmodelledNoise(const Eigen::Vector3d& w_b, const Eigen::Vector3d& f_b,
                            const Eigen::Matrix3d& C_nb) const;
  double Gate(int dof);
  void Inject(const Eigen::VectorXd& dx);

  FilterOptions opt_;
  StateLayout layout_;
  int n_ = kErrorStateDim;  ///< layout_.dim()
  Strapdown ins_;
  NominalState x_;
  Eigen::VectorXd calibration_;           ///< the calibration estimates (n_ - 15)
  bool imu_calibration_ = false;          ///< an IMU block is estimated: rows corrected by cal_
  bool measurement_calibration_ = false;  ///< lever_arm or time_offset is estimated
  ImuCalibration cal_;                    ///< calibration_'s IMU terms
  Eigen::VectorXd calibration_decay_;     ///< per calibration element: 1 / tau (0: a constant)
  Eigen::MatrixXd P_, Phi_acc_;
  Eigen::MatrixXd Qc_;
  Eigen::MatrixXd Qc_gap_;  ///< an IMU gap's extra noise (SetGapNoise)
  /// With IMU blocks: the integral over the sub-interval of [C_nb 0; 0 C_nb] times the
  /// correction's Jacobian (ImuCorrectionJacobian), columns from kBg on: F's att and vel rows
  /// there are this over the sub-interval's length.
  Eigen::MatrixXd acc_B_;
  /// With IMU blocks: d[w_c; f_c] / d(state) of the last propagated row (columns from kBg on),
  /// for the models whose innovations depend on the context's rates.
  Eigen::MatrixXd last_rate_jacobian_, prev_rate_jacobian_;
  // The last propagated increment's rates, bias-corrected with last_bias_ (rad/s, m/s^2).
  Eigen::Vector3d last_w_ib_b_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_f_b_ = Eigen::Vector3d::Zero();
  double last_dt_ = 0.0;  ///< s, that increment's row interval: the rates' white noise (Context)
  ImuBias last_bias_;
  // With lever_arm or time_offset: the corrected rows of the last kFilterRateSpan (rad, m/s, s)
  // and their sums, for the time offset's state rate (core/measurement_calibration.h).
  struct RateRow {
    Eigen::Vector3d dtheta, dv;
    double dt;
  };
  std::deque<RateRow> rate_rows_;
  Eigen::Vector3d rate_dtheta_ = Eigen::Vector3d::Zero(), rate_dv_ = Eigen::Vector3d::Zero();
  double rate_dt_ = 0.0;
  double acc_T_ = 0.0;                                      ///< s since the last flush
  Eigen::Vector3d acc_dv_n_ = Eigen::Vector3d::Zero();      ///< integrated C_nb f dt
  Eigen::Vector3d acc_dtheta_b_ = Eigen::Vector3d::Zero();  ///< integrated w_ib_b dt (corrected)
  Eigen::Vector3d acc_dv_b_ = Eigen::Vector3d::Zero();      ///< integrated f_b dt (corrected)
  bool unmodelled_ = false;  ///< unmodelled_noise on and the data set states some
  Eigen::Matrix3d C_start_ = Eigen::Matrix3d::Identity();  ///< C_nb at the sub-interval's start
  std::vector<double> gates_;  ///< chi-square threshold by dof (0: not computed yet)
  /// The current run of rejected measurements of each kind (re-acquisition).
  struct Rejected {
    TimeNs t;
    Eigen::VectorXd y;
    Eigen::MatrixXd R;
  };
  std::map<std::string, std::vector<Rejected>> runs_;
  /// Per kind: its last accepted measurement's time, and the first rejection since.
  std::map<std::string, TimeNs> last_accepted_, run_start_;
  std::vector<std::string> log_;
  double scale_since_reset_ = 1.0;
  Eigen::VectorXd D_since_reset_;
  bool hold_heading_ = false;

 public:
  /// What the filter did that a user should hear of (re-acquisitions), one line each.
  const std::vector<std::string>& log() const { return log_; }
};

/// Runs the filter over a data set: IMU rows in order, measurements at their exact times (a step
/// is split there; ScheduleMeasurements), output at the initial time and at every measurement
/// epoch (every distinct measurement time, also when updates are off).
Trajectory RunFilter(const Dataset& d, const FilterOptions& options,
                     std::vector<SmootherEpoch>* smoother = nullptr);

/// The Earth model the filter processes a data set in: the data set's, or its flat-Earth plane
/// at the origin if options.force_flat_earth (with normal gravity at the origin).
EarthModelOptions ProcessingEarth(const Dataset& d, const FilterOptions& options);

/// Binds every field of `o` that a user may set to `table` (names, units, ranges and help as
/// `seanav-run --list` prints them; docs/estimators.md, "Options").
void BindFilterOptions(FilterOptions* o, OptionTable* table);

/// Presets. `eskf`: the full filter. `paper_ekf`: the paper's loosely coupled EKF (flat Earth,
/// position-only updates, per-sample first-order propagation, P = (I - K H) P, no gate, no lever
/// arm). `ins`: dead reckoning with propagated covariance.
FilterOptions EskfOptions();
/// `rts`'s filter: eskf's, with hold_heading_at_rest off. The backward pass takes the filter's
/// gains for Kalman gains; a consider-state update is not one, and the smoother then carries
/// less of the heading the later motion reveals back into the rest (harbour seed 0: yaw RMS
/// 0.21 deg with the hold, 0.09 without). The smoothed heading at rest comes from that motion,
/// not from the filter's spurious information (docs/estimators.md, "At rest").
FilterOptions RtsFilterOptions();
FilterOptions PaperEkfOptions();
FilterOptions InsOptions();

}  // namespace seanav
