// What every estimator returns (docs/estimators.md): estimates at measurement epochs with their
// full error-state covariance, optionally a denser output without covariance, and the filter's
// innovations. The evaluation (seanav::eval) reads only this and the data set's truth, so every
// estimator is scored the same way.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/error_state.h"
#include "seanav/core/state_layout.h"
#include "seanav/core/time.h"

namespace seanav {

/// One state estimate without covariance (dense output: an hour at IMU rate with a 15 x 15
/// covariance per row would be 6 GB). Which parts are present depends on the estimator (a
/// GNSS-only solution has no attitude and no biases).
struct StateEstimate {
  TimeNs t = 0;
  earth::Geodetic pos;  ///< lat, lon (rad), h (m) of the IMU (of the antenna if the
                        ///< trajectory's `antenna_positions` is set)
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  ///< rad/s
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();  ///< m/s^2
};

/// An estimate with its error-state covariance (at the initial time and at measurement epochs).
struct EstimateEpoch : StateEstimate {
  /// Error-state covariance in the conventions' order (m, m/s, rad, rad/s, m/s^2); only the
  /// blocks of present parts are meaningful.
  ErrorCovariance P = ErrorCovariance::Zero();
  bool has_covariance = false;
  /// The calibration estimates (the trajectory's layout: its elements after the 15, in state
  /// order, units as core/state_layout.h states), empty if the estimator estimated none, and
  /// their covariance (the cross terms with the 15 are not kept).
  Eigen::VectorXd calibration;
  Eigen::MatrixXd calibration_P;
};

/// One measurement update as the filter saw it, of any kind (core/measurement.h).
struct Innovation {
  TimeNs t = 0;           ///< time of validity (ns)
  std::string kind;       ///< measurement kind ("gnss_position", "gnss_velocity", ...)
  Eigen::VectorXd y;      ///< z (-) h(x), in the kind's components (their units)
  Eigen::MatrixXd S;      ///< its predicted covariance H P H^T + R
  double nis = 0.0;       ///< y^T S^-1 y (chi-square with y.size() dof if consistent)
  bool rejected = false;  ///< true if the chi-square gate refused it
  /// > 0: this update re-acquired the measurement after a run of rejected ones (the filter's
  /// re-acquisition rule, docs/estimators.md): the navigation covariance was first scaled by
  /// this factor, and y, S and nis are those of the update made with it.
  double reacquire_scale = 0.0;
};

/// The component names (with units) of one measurement kind, as the estimator's model gave
/// them: what innovations.csv labels the rows of that kind with.
struct InnovationKind {
  std::string kind;
  std::vector<std::string> components;
};

/// A lower bound on the estimation error at one epoch (the `crlb` estimator, docs/smoothers.md):
/// 1-sigma per error-state component (m, m/s, rad, rad/s, m/s^2), the square roots of the bound
/// covariance's diagonal, in the filter's error-state order.
struct BoundEpoch {
  TimeNs t = 0;
  Vector15d smoothing = Vector15d::Zero();  ///< S: given every measurement of the voyage
  Vector15d filtering = Vector15d::Zero();  ///< F: given the measurements up to t
  Vector15d lag = Vector15d::Zero();        ///< L: given the measurements up to a fixed lag after t
  /// With calibration blocks (the trajectory's layout): the same three bounds' 1-sigma of each
  /// calibration element, in state order; empty without.
  Eigen::VectorXd calibration_smoothing, calibration_filtering, calibration_lag;
};

/// Named values as text, in order: {key, value} (estimator options as given or as used).
using OptionValues = std::vector<std::pair<std::string, std::string>>;

struct Trajectory {
  std::string estimator;
  /// The error state the estimator ran with: the 15, then the calibration blocks whose
  /// estimates each epoch's `calibration` holds.
  StateLayout layout;
  bool has_velocity = true;
  bool has_attitude = true;
  bool has_biases = true;
  /// true for a GNSS-only solution: positions are of the antenna, scored against its truth.
  bool antenna_positions = false;
  std::vector<EstimateEpoch> epochs;  ///< at measurement epochs, with covariance
  std::vector<StateEstimate> dense;   ///< optional denser output (e.g. IMU rate), no covariance
  /// A fixed-lag smoother's estimate of its newest state as each epoch arrives (epochs holds
  /// each state's lagged estimate, made when it leaves the window). Empty for other estimators.
  std::vector<EstimateEpoch> online;
  /// Bounds instead of estimates (`crlb`; epochs is then empty: nothing to score).
  std::vector<BoundEpoch> bounds;
  std::vector<Innovation> innovations;
  /// The kinds in `innovations` with their component names (one entry per kind).
  std::vector<InnovationKind> innovation_kinds;
  /// Every option the estimator ran with (defaults included), as text: recorded beside outputs.
  OptionValues options;
  /// What the estimator did that a user should hear of, one line each in time order, starting
  /// with the time ("t = 1500.000 s: ..."): re-acquisitions, for example.
  std::vector<std::string> log;
};

}  // namespace seanav
