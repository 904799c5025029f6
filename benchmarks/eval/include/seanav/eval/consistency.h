// Consistency of an estimator's own uncertainty (docs/metrics.md): chi-square bounds, NEES over
// Monte-Carlo runs, and the NIS and whiteness of the innovations of every measurement kind (the
// only consistency check on real logs). Kinds are told apart by their name and dimension alone,
// so a new measurement kind needs nothing here.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "seanav/core/estimate.h"
#include "seanav/core/time.h"
#include "seanav/eval/errors.h"

namespace seanav::eval {

// ---- Chi-square bounds ----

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

// ---- Monte-Carlo NEES ----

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

// ---- NIS and whiteness of the innovations, per measurement kind ----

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
  int dim = 0;                       ///< components per element
  int max_lag = 0;                   ///< lags computed (min(options.max_lag, n - 1))
  double band = 0.0;                 ///< z / sqrt(n)
  std::vector<Eigen::VectorXd> acf;  ///< acf[l - 1] = r(l) per component, l = 1..max_lag
  double frac_inside = 0.0;          ///< fraction of the dim x max_lag values with |r| <= band
  /// Ljung-Box portmanteau statistic per component, Q = n (n + 2) sum_l r(l)^2 / (n - l), which
  /// is chi-square(max_lag) for a white sequence (Ljung & Box 1978, Biometrika 65(2)).
  Eigen::VectorXd ljung_box;
  /// chi2inv(1 - (1 - c) / dim, max_lag): the per-component threshold, Bonferroni-corrected
  /// over the components.
  double ljung_box_threshold = 0.0;
  /// Every component's Q below the threshold. False if max_lag < 1.
  bool white = false;
};

/// Whiteness of a sequence of vectors (all of one size) already whitened (unit covariance
/// expected). Throws std::invalid_argument if the sizes differ.
Whiteness ComputeWhiteness(const std::vector<Eigen::VectorXd>& w, int max_lag,
                           double confidence = 0.95);

/// The NIS of one measurement kind.
struct NisKindResult {
  std::string kind;          ///< measurement kind (core/measurement.h)
  int dof = 0;               ///< its dimension: the NIS is chi-square(dof)
  std::size_t count = 0;     ///< innovations used
  std::size_t rejected = 0;  ///< innovations of this kind the gate rejected (used or not)
  double mean_nis = 0.0;     ///< NaN if count == 0 (dof expected)
  Interval bounds;           ///< ChiSquareAverageBounds(dof, 1, confidence): [0.216, 9.35], 3 dof
  double frac_inside = 0.0;  ///< fraction of NIS values inside bounds (NaN if count == 0)
  Whiteness whiteness;
};

/// One result per kind found in the innovations, in the order each kind first appears.
struct NisResult {
  std::vector<NisKindResult> kinds;
  /// The kind of that name, or nullptr if there was none.
  const NisKindResult* Find(const std::string& kind) const;
};

/// NIS per kind, recomputed as y^T S^-1 y from y and S (the stored `nis` is not read). An
/// innovation whose S is not positive definite, or whose size differs from its kind's first,
/// throws std::invalid_argument.
NisResult ComputeNis(const std::vector<Innovation>& innovations, const NisOptions& options = {});

/// The innovations' negative log-likelihood under the estimator's own model, up to a constant:
/// 0.5 sum_k (min(y_k^T S_k^-1 y_k, nis_cap) + ln det S_k) over every innovation, rejected ones
/// included with their NIS capped (so one outlier cannot decide, and a run that rejects more is
/// not rewarded for it). The lower, the better the data fit the model: seanav-run
/// --estimate-time-offset compares IMU-GNSS time offsets by it. An S that is not positive
/// definite throws std::invalid_argument.
double InnovationNegLogLikelihood(const std::vector<Innovation>& innovations, double nis_cap);

/// NIS averaged over Monte-Carlo runs, innovation by innovation, of one kind.
struct MonteCarloNisKind {
  std::string kind;
  int dof = 0;
  std::vector<TimeNs> t;     ///< common innovation times of this kind
  std::vector<double> mean;  ///< mean NIS over runs (NaN where a run's innovation is left out)
  Interval bounds;           ///< ChiSquareAverageBounds(dof, runs, confidence)
  std::size_t n_finite = 0;
  double frac_inside = 0.0;  ///< NaN if n_finite == 0
  double overall_mean = 0.0;
};
struct MonteCarloNis {
  std::size_t runs = 0;
  std::vector<MonteCarloNisKind> kinds;  ///< in the order each kind first appears in run 0
  const MonteCarloNisKind* Find(const std::string& kind) const;
};

/// runs[r] is the innovation list of run r. Each kind must have the same times in every run;
/// throws std::invalid_argument if not or if runs is empty.
MonteCarloNis AggregateNis(const std::vector<std::vector<Innovation>>& runs,
                           const NisOptions& options = {});

}  // namespace seanav::eval
