// Metrics: the one place where estimates are scored, used by every benchmark and test.
//
// Everything here reads only a Trajectory (core/estimate.h), the data set's truth and its Earth
// model options, so every estimator is scored the same way. Conventions (docs/conventions.md):
//  - errors are "true minus estimate";
//  - position error dp_n: metres north, east, down in the tangent plane at the *estimate*,
//    EarthModel::Difference(truth, est), which is earth::NedDifference(truth, est) in the WGS-84
//    model and the plain NED difference of the fixed tangent plane in flat-Earth mode;
//  - attitude error phi_n = Log(C_nb,true C_nb,est^T) (rad), so C_true = Exp(phi_n) C_est;
//  - NEES and NIS use the 3x3 blocks of the conventions' 15-state order (kPos, kVel, kAtt).
//
// Errors in the inputs (truth not strictly increasing, an epoch outside the truth span, runs on
// different time grids) throw std::invalid_argument; files that cannot be written throw
// DataError (core/csv.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/estimate.h"
#include "seanav/core/time.h"

namespace seanav::eval {

// ------------------------------------------------------------------------------------------------
// Truth at arbitrary times
// ------------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------------
// Per-run errors
// ------------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------------
// Summaries
// ------------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------------
// Chi-square consistency bounds
// ------------------------------------------------------------------------------------------------

struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  bool Contains(double x) const { return x >= lo && x <= hi; }
};

/// Two-sided bounds for the average of `runs` independent chi-square(dof) variables:
/// [chi2inv((1 - c)/2, dof runs) / runs, chi2inv((1 + c)/2, dof runs) / runs] (Bar-Shalom,
/// Li & Kirubarajan, "Estimation with Applications to Tracking and Navigation" (2001),
/// Sec. 5.4.2). For dof 3, c 0.95: runs 1 gives [0.216, 9.35], runs 50 gives [2.36, 3.72].
/// Throws std::invalid_argument for dof < 1, runs < 1 or c outside (0, 1).
Interval ChiSquareAverageBounds(int dof, int runs, double confidence = 0.95);

// ------------------------------------------------------------------------------------------------
// Monte-Carlo NEES
// ------------------------------------------------------------------------------------------------

/// One NEES block averaged over runs, epoch by epoch.
struct AverageNees {
  std::vector<double> mean;   ///< per epoch index: mean over runs (NaN if any run has NaN)
  std::size_t n_finite = 0;   ///< epochs with a finite mean
  double frac_inside = 0.0;   ///< fraction of those inside `bounds` (NaN if n_finite == 0)
  double overall_mean = 0.0;  ///< mean of the finite per-epoch means (NaN if none)
};

struct MonteCarloResult {
  std::size_t runs = 0;
  std::vector<TimeNs> t;  ///< the common time grid
  Interval bounds;        ///< ChiSquareAverageBounds(3, runs, 0.95)
  AverageNees pos, vel, att;
  Summary pooled;  ///< Summarize(runs)
};

/// Aggregates Monte-Carlo runs of one estimator. All runs must have the same epoch times
/// (same count and the same t at each index); throws std::invalid_argument if not, or if
/// `runs` is empty.
MonteCarloResult AggregateRuns(const std::vector<ErrorSeries>& runs);

// ------------------------------------------------------------------------------------------------
// NIS of the GNSS innovations and their whiteness (the only consistency check on real logs)
// ------------------------------------------------------------------------------------------------

struct NisOptions {
  /// Lags 1..max_lag of the autocorrelation.
  int max_lag = 10;
  /// false (default): innovations the filter's gate rejected are left out (the filter did not
  /// use them; on real logs they are mostly outliers). Their number is reported either way.
  bool include_rejected = false;
  /// Two-sided confidence of the NIS interval, the autocorrelation band and the Ljung-Box test.
  double confidence = 0.95;
};

/// Sample autocorrelation of the whitened innovations w = S^-1/2 y (symmetric square root),
/// per component, taken as a sequence in time order (gaps in time are ignored):
/// r_k(l) = c_k(l) / c_k(0), c_k(l) = 1/n sum_{i=0}^{n-1-l} (w_k,i - mean_k)(w_k,i+l - mean_k)
/// (Box, Jenkins & Reinsel, "Time Series Analysis", Eq. 2.1.12). For a white sequence r(l) is
/// approximately N(0, 1/n) (Bartlett), hence the band +-z/sqrt(n) (z = 1.96 at 95%); Mehra
/// (1970, IEEE TAC 15(2)) uses this as the innovation whiteness test of a Kalman filter.
struct Whiteness {
  std::size_t n = 0;                 ///< length of the sequence
  int max_lag = 0;                   ///< lags computed (min(options.max_lag, n - 1))
  double band = 0.0;                 ///< z / sqrt(n)
  std::vector<Eigen::Vector3d> acf;  ///< acf[l - 1] = r(l) per component, l = 1..max_lag
  double frac_inside = 0.0;          ///< fraction of the 3 max_lag values with |r| <= band
  /// Ljung-Box portmanteau statistic per component, Q = n (n + 2) sum_l r(l)^2 / (n - l), which
  /// is chi-square(max_lag) for a white sequence (Ljung & Box 1978, Biometrika 65(2)).
  Eigen::Vector3d ljung_box = Eigen::Vector3d::Zero();
  /// chi2inv(1 - (1 - c) / 3, max_lag): the per-component threshold, Bonferroni-corrected over
  /// the three components.
  double ljung_box_threshold = 0.0;
  /// All three Q below the threshold. False if max_lag < 1.
  bool white = false;
};

/// Whiteness of a sequence of 3-vectors already whitened (unit covariance expected).
Whiteness ComputeWhiteness(const std::vector<Eigen::Vector3d>& w, int max_lag,
                           double confidence = 0.95);

struct NisKindResult {
  std::size_t count = 0;     ///< innovations used
  std::size_t rejected = 0;  ///< innovations of this kind the gate rejected (used or not)
  double mean_nis = 0.0;     ///< NaN if count == 0
  Interval bounds;           ///< ChiSquareAverageBounds(3, 1, confidence): [0.216, 9.35] at 95%
  double frac_inside = 0.0;  ///< fraction of NIS values inside bounds (NaN if count == 0)
  Whiteness whiteness;
};

struct NisResult {
  NisKindResult position, velocity;
};

/// NIS per kind, recomputed as y^T S^-1 y from y and S (the stored `nis` is not read). An
/// innovation whose S is not positive definite throws std::invalid_argument.
NisResult ComputeNis(const std::vector<Innovation>& innovations, const NisOptions& options = {});

/// NIS averaged over Monte-Carlo runs, innovation by innovation, per kind.
struct MonteCarloNisKind {
  std::vector<TimeNs> t;     ///< common innovation times of this kind
  std::vector<double> mean;  ///< mean NIS over runs (NaN where a run's innovation is left out)
  Interval bounds;           ///< ChiSquareAverageBounds(3, runs, confidence)
  std::size_t n_finite = 0;
  double frac_inside = 0.0;  ///< NaN if n_finite == 0
  double overall_mean = 0.0;
};
struct MonteCarloNis {
  std::size_t runs = 0;
  MonteCarloNisKind position, velocity;
};

/// runs[r] is the innovation list of run r. Each kind must have the same times in every run;
/// throws std::invalid_argument if not or if runs is empty.
MonteCarloNis AggregateNis(const std::vector<std::vector<Innovation>>& runs,
                           const NisOptions& options = {});

// ------------------------------------------------------------------------------------------------
// GNSS outages
// ------------------------------------------------------------------------------------------------

struct Outage {
  TimeNs start = 0;  ///< last fix before the gap
  TimeNs end = 0;    ///< first fix after the gap
  double duration_s = 0.0;
  /// Scores from an ErrorSeries over the epochs strictly inside the gap, start < t < end (at the
  /// fix times a filter's output is already updated; NaN, epochs == 0 if none):
  std::size_t epochs = 0;
  double max_horizontal = 0.0;  ///< m, largest horizontal error in the gap
  TimeNs t_max = 0;             ///< when it occurred
  double end_horizontal = 0.0;  ///< m, horizontal error at the last epoch with t < end
  TimeNs t_end_epoch = 0;       ///< that epoch's time
};

/// Gaps between consecutive fixes longer than factor * nominal_interval (strictly). Fix times
/// must be strictly increasing and nominal_interval > 0; throws std::invalid_argument if not.
/// The scores are NaN until ScoreOutages fills them.
std::vector<Outage> FindOutages(const std::vector<TimeNs>& fix_times, TimeNs nominal_interval,
                                double factor = 1.5);
/// Fills the scores of each outage from `errors` (typically ComputeDenseErrors).
void ScoreOutages(const ErrorSeries& errors, std::vector<Outage>* outages);
/// The fix times of a data set's GNSS file.
std::vector<TimeNs> FixTimes(const std::vector<GnssFix>& gnss);

// ------------------------------------------------------------------------------------------------
// Output
// ------------------------------------------------------------------------------------------------

/// A plain-text table, one row per summary: estimator, horizontal RMS / max / p95 (m), 3D RMS
/// (m), velocity RMS (m/s), roll / pitch / yaw RMS (deg), mean NEES pos / vel / att. Missing
/// values print as "-".
std::string FormatSummaryTable(const std::vector<Summary>& summaries);
void PrintSummaryTable(std::ostream& os, const std::vector<Summary>& summaries);

/// Column names of WriteErrorCsv (units in the names: _m, _m_s, _rad, _deg).
const std::vector<std::string>& ErrorCsvColumns();
/// Writes an ErrorSeries as CSV: t_s, interpolated, position (m), velocity (m/s), phi (rad),
/// Euler angle errors (deg), NEES. NaN is written as "nan". Throws DataError.
void WriteErrorCsv(const ErrorSeries& errors, const std::string& path);

}  // namespace seanav::eval
