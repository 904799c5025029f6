// Errors against the truth: the one place where estimates are scored, used by every benchmark
// and test (seanav::eval; consistency.h, outages.h and report.h build on it).
//
// Everything here reads only a Trajectory (core/estimate.h), the data set's truth and its Earth
// model options, so every estimator is scored the same way. Conventions (docs/conventions.md):
//  - errors are "true minus estimate";
//  - position error dp_n: metres north, east, down in the tangent plane at the *estimate*,
//    EarthModel::Difference(truth, est), which is earth::NedDifference(truth, est) in the WGS-84
//    model and the plain NED difference of the fixed tangent plane in flat-Earth mode;
//  - attitude error phi_n = Log(C_nb,true C_nb,est^T) (rad), so C_true = Exp(phi_n) C_est;
//  - NEES uses the 3x3 blocks of the conventions' 15-state order (kPos, kVel, kAtt); NIS
//    (consistency.h) the dimension of each measurement kind.
//
// Errors in the inputs (truth not strictly increasing, an epoch outside the truth span, runs on
// different time grids) throw std::invalid_argument; files that cannot be written throw
// DataError (core/csv.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/estimate.h"
#include "seanav/core/time.h"

namespace seanav::eval {

// ---- Truth at arbitrary times ----

/// The truth at time t. An exact time match returns that row. Otherwise the two neighbouring rows
/// r0 (t0 < t) and r1 (t1 > t) are interpolated with a = (t - t0) / (t1 - t0):
///  - position (IMU and antenna): r0 (+) a * (r1 (-) r0), with (-) / (+) the Earth model's
///    Difference / Displace (tangent plane at r0; exact, so linear motion in ECEF, or in the
///    flat-Earth plane, is reproduced exactly);
///  - velocity and biases: linearly;
///  - attitude: slerp, q = Exp(a Log(q1 q0^-1)) q0 (constant angular rate about a fixed axis is
///    reproduced exactly).
/// Throws std::invalid_argument if truth is empty or not strictly increasing in time, or if t is
/// outside [truth.front().t, truth.back().t]. *interpolated (optional) is set to false for an
/// exact match.
TruthRecord TruthAt(const std::vector<TruthRecord>& truth, TimeNs t,
                    const EarthModelOptions& earth = {}, bool* interpolated = nullptr);

// ---- Per-run errors ----

/// The error of one estimate against the truth at its time. Parts the trajectory does not have
/// (has_velocity / has_attitude false) are NaN; NEES is NaN where the epoch has no covariance,
/// the part is absent, or its 3x3 covariance block is not positive definite.
struct EpochError {
  TimeNs t = 0;
  bool interpolated = false;  ///< true if the truth was interpolated between two rows
  Eigen::Vector3d dp_n = Eigen::Vector3d::Zero();   ///< true - est, m north, east, down
  double horizontal = 0.0;                          ///< |dp_n(0:1)|, m
  double norm3d = 0.0;                              ///< |dp_n|, m
  Eigen::Vector3d dv_n = Eigen::Vector3d::Zero();   ///< true - est, m/s
  double vel_norm = 0.0;                            ///< |dv_n|, m/s
  Eigen::Vector3d phi_n = Eigen::Vector3d::Zero();  ///< Log(C_true C_est^T), rad
  double roll = 0.0;      ///< roll_true - roll_est wrapped to (-pi, pi], rad (ZYX Euler angles)
  double pitch = 0.0;     ///< pitch_true - pitch_est, rad
  double yaw = 0.0;       ///< yaw_true - yaw_est wrapped to (-pi, pi], rad
  double nees_pos = 0.0;  ///< dp^T P_pos^-1 dp (3 dof)
  double nees_vel = 0.0;  ///< dv^T P_vel^-1 dv (3 dof)
  double nees_att = 0.0;  ///< phi^T P_att^-1 phi (3 dof)
  /// Bias errors, true - est (rad/s, m/s^2), and their NEES (3 dof each); NaN without biases.
  Eigen::Vector3d db_g = Eigen::Vector3d::Zero(), db_a = Eigen::Vector3d::Zero();
  double nees_bg = 0.0, nees_ba = 0.0;
};

struct ErrorSeries {
  std::string estimator;
  bool has_velocity = true;
  bool has_attitude = true;
  bool antenna_positions = false;  ///< positions were compared with the antenna's truth
  std::vector<EpochError> epochs;  ///< in the order of the trajectory's epochs
};

/// Errors at the trajectory's `epochs` (with NEES). If traj.antenna_positions, the position is
/// compared with the truth's antenna position. `earth` must be the data set's Earth model
/// (DatasetInfo::earth): it decides how positions are differenced (see the file comment).
/// Throws std::invalid_argument (see TruthAt).
ErrorSeries ComputeErrors(const Trajectory& traj, const std::vector<TruthRecord>& truth,
                          const EarthModelOptions& earth = {});
/// The same at the trajectory's `dense` output (NEES NaN there unless dense epochs carry a
/// covariance).
ErrorSeries ComputeDenseErrors(const Trajectory& traj, const std::vector<TruthRecord>& truth,
                               const EarthModelOptions& earth = {});
/// The same for any list of estimates with the flags of `traj`.
ErrorSeries ComputeErrorsAt(const Trajectory& traj, const std::vector<EstimateEpoch>& estimates,
                            const std::vector<TruthRecord>& truth,
                            const EarthModelOptions& earth = {});
/// The same for estimates without covariance (NEES NaN).
ErrorSeries ComputeErrorsAt(const Trajectory& traj, const std::vector<StateEstimate>& estimates,
                            const std::vector<TruthRecord>& truth,
                            const EarthModelOptions& earth = {});

/// The same with the data set's truth and Earth model (the safe way: flat-Earth data sets are
/// differenced in their tangent plane). Throws std::invalid_argument if it has no truth.
ErrorSeries ComputeErrors(const Trajectory& traj, const Dataset& dataset);
ErrorSeries ComputeDenseErrors(const Trajectory& traj, const Dataset& dataset);

/// x^T P^-1 x for a symmetric positive-definite P (Cholesky); NaN if P is not positive definite
/// or not finite.
double Mahalanobis2(const Eigen::Vector3d& x, const Eigen::Matrix3d& P);

// ---- Summaries ----

/// The p-quantile (p in [0, 1]) of `values`, by linear interpolation between order statistics
/// (Hyndman & Fan 1996, definition 7; the default of numpy.percentile and R's quantile): with
/// the values sorted ascending x_0 <= ... <= x_{n-1}, h = (n - 1) p,
/// Q(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)). NaN for an empty input.
/// Throws std::invalid_argument if p is outside [0, 1].
double Percentile(std::vector<double> values, double p);

/// Statistics of one scalar error over epochs. max and p95 are of the absolute values; NaN
/// values (absent parts) are skipped; all NaN if n == 0.
struct Stats {
  std::size_t n = 0;  ///< number of finite values used
  double rms = 0.0;
  double max = 0.0;  ///< max |x|
  double p95 = 0.0;  ///< Percentile(|x|, 0.95)
};
Stats ComputeStats(const std::vector<double>& values);

struct Summary {
  std::string estimator;
  std::size_t epochs = 0;  ///< epochs summarized (over all runs for a pooled summary)
  std::size_t runs = 1;
  Stats horizontal, norm3d, north, east, down;  ///< m
  Stats vel3d;                                  ///< |dv_n|, m/s
  Stats roll, pitch, yaw;                       ///< Euler angle errors, rad
  /// Mean NEES per block over the epochs where it is finite (NaN if none); the counts say how
  /// many epochs that was.
  double mean_nees_pos = 0.0, mean_nees_vel = 0.0, mean_nees_att = 0.0;
  std::size_t n_nees_pos = 0, n_nees_vel = 0, n_nees_att = 0;
};

Summary Summarize(const ErrorSeries& errors);
/// Pooled over Monte-Carlo runs: every epoch of every run counts once (RMS over all of them,
/// max over all, p95 of all). Throws std::invalid_argument if runs is empty.
Summary Summarize(const std::vector<ErrorSeries>& runs);

}  // namespace seanav::eval
