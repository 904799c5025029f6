// What every estimator shares (docs/estimators.md, "Options"): which measurements it takes, the
// honest-noise model, IMU gaps, the key states inside gaps of the measurements, the innovation
// gate and when a refused run of measurements is re-acquired. FilterOptions (solvers/eskf.h) and
// SmootherOptions (solvers/smoother.h) derive from CommonOptions, so each of these is declared,
// defaulted, validated and bound once, and ScheduleMeasurements (solvers/schedule.h) takes it from
// either: the filter and the smoothers cannot drift apart on what they see.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "seanav/core/imu_faults.h"
#include "seanav/core/noise.h"
#include "seanav/core/state_layout.h"
#include "seanav/solvers/aiding.h"
#include "seanav/solvers/options.h"

namespace seanav {

struct CommonOptions {
  // --- Which measurements (ScheduleMeasurements).
  bool use_position = true;   ///< GNSS positions (filter updates, smoother factors)
  bool use_velocity = true;   ///< GNSS velocities (when the data set has them)
  bool use_lever_arm = true;  ///< false: treat the antenna as at the IMU (the paper has none)
  /// The measurement kinds used, by name (gnss_position, gnss_velocity, the data set's series'
  /// kinds, the aiding kinds); empty: every kind. A kind left out is not used at all; a name
  /// that is not a registered kind is an error (ScheduleMeasurements). use_position and
  /// use_velocity still switch the GNSS kinds off on their own.
  std::vector<std::string> use;
  /// Stationary updates (ZUPT, ZARU) and the non-holonomic constraint (solvers/aiding.h):
  /// measurements of their own kinds, scheduled with the data set's.
  AidingOptions aiding;

  // --- The noise model.
  /// Honest noise for errors outside the model (docs/estimators.md, "Honest noise"): the data
  /// set's imu.unmodelled sigmas as process noise (the filter) or preintegration noise (the
  /// smoothers), bias random walk and bias prior, and GNSS errors correlated in time
  /// (gnss.correlated) weighted by the information they carry. No effect on a data set that
  /// states none (model-matched).
  bool unmodelled_noise = true;
  /// s: scale-factor, misalignment and g-sensitivity errors (constant in a run, proportional to
  /// the rates and forces) enter as white noise of their variance times this time.
  double unmodelled_correlation_time = 10.0;
  /// s: a bias instability B enters as a bias random walk of density B^2 / this time (the walk
  /// reaches B in it).
  double bias_instability_time = 100.0;
  /// IMU gaps (core/imu_faults.h, docs/estimators.md "IMU gaps"): a row longer than
  /// imu_gap.factor x the data set's interval is crossed in steps of that interval with the
  /// row's rates held, the coning/sculling history reset, and the gap's extra noise.
  ImuGapOptions imu_gap;

  // --- Calibration states (docs/conventions.md, "Calibration blocks"; docs/estimators.md,
  // "Calibration states").
  /// The calibration blocks estimated beside the 15 navigation and bias elements, by name
  /// (core/state_layout.h), in any order; empty: none. An estimated term leaves the honest noise.
  std::vector<std::string> calibration;
  /// s: each calibration element is a first-order Gauss-Markov process of this correlation time,
  /// its steady-state sigma the prior's; +inf (the default): a random constant.
  double calibration_tau = std::numeric_limits<double>::infinity();
  /// Prior 1-sigma of the IMU blocks where the data set records none (imu.unmodelled); 0: the
  /// data set's. Only gyro_scale, accel_scale, gyro_misalignment, accel_misalignment and
  /// gyro_g_sensitivity are read.
  ImuUnmodelledErrors calibration_prior;
  /// m: prior 1-sigma of each element of the lever_arm block, a correction to the lever arm the
  /// data set records (no data set records how well it knows it). 0.3 m: a lever arm measured
  /// by tape or drawing is good to centimetres, but one guessed or taken from the wrong point
  /// (the car's reference point for the IMU's, the antenna's base for its phase centre) is off
  /// by decimetres, as far as the roof of a car or the mast of a small vessel allows.
  double calibration_prior_lever_arm = 0.3;
  /// s: prior 1-sigma of the time_offset block, a correction to the offset the data set
  /// applied. 0.1 s: a logger that stamps rows on arrival puts a consumer IMU 10-150 ms off the
  /// receiver's time (the drive log's arrival stamps: 142 ms, docs/logs.md); a larger offset
  /// should be measured and set in the log's config, where the first-order model of the block
  /// (core/measurement_calibration.h) is not needed.
  double calibration_prior_time_offset = 0.1;

  // --- Key states and the gate.
  /// s: inside a gap of the measurements, a key epoch every key_interval: the smoothers' states,
  /// and the epochs at which rts smooths the gap from both sides.
  double key_interval = 1.0;
  /// Chi-square gate of each measurement with its dof (0 = none; 0.999: 16.27 for 3 dof). The
  /// filter: against its prediction. `window`: against the window's prediction. `batch`: against
  /// the rts start, then against its own solution (SmootherOptions).
  double gate_probability = 0.999;

  // --- Re-acquisition (docs/estimators.md, "Re-acquisition"): when a run of refused
  // measurements of one kind is taken back. How it is taken back is each estimator's own (the
  // filter scales its covariance after a consistency test, FilterOptions::reacquire_*; the window
  // re-solves its states with the measurement).
  /// After this many consecutive refused measurements of one kind (0 = never, else >= 3).
  int reacquire_after = 3;
  /// s: a run whose first rejection comes at least this long after the kind's last accepted
  /// measurement follows an outage (a lockout: the INS drifted while the sensor was away) and
  /// may re-acquire at once. A run inside a stream of measurements that keeps coming is model
  /// mismatch, not a lockout: it may re-acquire only after it has lasted reacquire_lockout.
  double reacquire_gap = 3.0;
  double reacquire_lockout = 10.0;  ///< s

  /// The first problem found, or empty.
  std::string ValidateCommon() const;
};

/// The layout of the state `o` asks for (the 15, then o.calibration's blocks). Throws
/// std::invalid_argument for a name that is not a block.
StateLayout LayoutOf(const CommonOptions& o);

/// The prior 1-sigma of each calibration element of `layout` (layout.dim() - 15 of them, in
/// state order): o.calibration_prior's where set (> 0), else the data set's unmodelled errors'
/// (CalibrationPriorSigma). Throws std::invalid_argument naming the block, and where its prior
/// can be given, for a block that has neither.
Eigen::VectorXd CalibrationPrior(const StateLayout& layout, const ImuUnmodelledErrors& dataset,
                                 const CommonOptions& o);

/// Binds every field of CommonOptions to `table`, in the order above (seanav-run --set, --list).
void BindCommonOptions(CommonOptions* o, OptionTable* table);

}  // namespace seanav
