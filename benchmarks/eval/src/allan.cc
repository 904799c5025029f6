// Overlapping Allan deviation and the read-off of N, B, K (allan.h, docs/allan.md).
#include "seanav/eval/allan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace seanav::eval {

std::string AllanOptions::Validate() const {
  if (points_per_decade < 1) return "points_per_decade must be >= 1";
  if (!(min_clusters >= 2.0) || !std::isfinite(min_clusters)) return "min_clusters must be >= 2";
  if (!(slope_tolerance > 0.0 && slope_tolerance < 0.5))
    return "slope_tolerance must be in (0, 0.5)";
  if (!(slope_window_decades > 0.0 && slope_window_decades <= 2.0))
    return "slope_window_decades must be in (0, 2]";
  if (min_region_points < 1) return "min_region_points must be >= 1";
  return {};
}

double AllanCurve::RelativeError(std::size_t i) const {
  const double c = clusters.at(i);
  return c > 1.0 ? 1.0 / std::sqrt(2.0 * (c - 1.0)) : std::numeric_limits<double>::infinity();
}

double BiasInstabilityFactor() { return std::sqrt(2.0 * std::log(2.0) / M_PI); }

AllanCurve OverlappingAllanDeviation(const std::vector<double>& rate, double dt,
                                     const AllanOptions& options) {
  const std::string err = options.Validate();
  if (!err.empty()) throw std::invalid_argument("Allan options: " + err);
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("Allan deviation: the sample interval must be > 0 s");
  const std::int64_t M = static_cast<std::int64_t>(rate.size());
  for (std::int64_t k = 0; k < M; ++k)
    if (!std::isfinite(rate[static_cast<std::size_t>(k)])) {
      std::ostringstream o;
      o << "Allan deviation: sample " << k << " is not finite ("
        << rate[static_cast<std::size_t>(k)] << ")";
      throw std::invalid_argument(o.str());
    }
  const std::int64_t m_max =
      static_cast<std::int64_t>(std::floor(static_cast<double>(M) / options.min_clusters));
  if (m_max < 2) {
    std::ostringstream o;
    o << "Allan deviation: " << M << " samples are too few (need at least "
      << static_cast<std::int64_t>(std::ceil(2.0 * options.min_clusters))
      << " for two cluster sizes with " << options.min_clusters
      << " clusters each; an hour or more of data "
      << "is needed to see the bias instability and rate random walk)";
    throw std::invalid_argument(o.str());
  }

  // theta_k = sum_{j<k} (y_j - mean), in long double with the mean removed: the Allan variance
  // does not see a constant, and without it an accelerometer's g would grow the sum to ~1e5 and
  // cost digits in the second differences.
  long double mean = 0.0L;
  for (double y : rate) mean += y;
  mean /= static_cast<long double>(M);
  // A constant series gives exact zeros (the rounded mean could differ from the value).
  if (std::all_of(rate.begin(), rate.end(), [&](double y) { return y == rate[0]; })) mean = rate[0];
  std::vector<long double> theta(static_cast<std::size_t>(M) + 1);
  theta[0] = 0.0L;
  for (std::int64_t k = 0; k < M; ++k)
    theta[static_cast<std::size_t>(k) + 1] =
        theta[static_cast<std::size_t>(k)] + (rate[static_cast<std::size_t>(k)] - mean);

  AllanCurve c;
  c.dt = dt;
  c.samples = M;
  std::int64_t last = 0;
  for (int j = 0;; ++j) {
    const std::int64_t m =
        std::llround(std::pow(10.0, static_cast<double>(j) / options.points_per_decade));
    if (m > m_max) break;
    if (m == last) continue;
    last = m;
    // sigma^2 = sum (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 m^2 (M - 2m + 1)), theta in
    // rate x samples (the dt of theta = dt * sum cancels against tau = m dt).
    long double s = 0.0L;
    const std::int64_t n_terms = M - 2 * m + 1;
    const long double* t = theta.data();
    for (std::int64_t k = 0; k < n_terms; ++k) {
      const long double d = t[k + 2 * m] - 2.0L * t[k + m] + t[k];
      s += d * d;
    }
    const double avar =
        static_cast<double>(s / (2.0L * static_cast<long double>(m) * static_cast<long double>(m) *
                                 static_cast<long double>(n_terms)));
    c.m.push_back(m);
    c.tau.push_back(static_cast<double>(m) * dt);
    c.adev.push_back(std::sqrt(std::max(avar, 0.0)));
    c.clusters.push_back(static_cast<double>(M) / static_cast<double>(m));
  }
  return c;
}

namespace {

// Least-squares slope of log(adev) against log(tau) over the points within +-w decades of i and
// at least its two neighbours (the cluster sizes are sparse at the shortest taus); NaN if fewer
// than two positive points are in the window.
double LocalSlope(const AllanCurve& c, std::size_t i, double w) {
  const double li = std::log10(c.tau[i]);
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t j = 0; j < c.tau.size(); ++j) {
    const double lj = std::log10(c.tau[j]);
    const bool neighbour = j + 1 == i || j == i + 1;
    if ((std::abs(lj - li) > w + 1e-12 && !neighbour) || !(c.adev[j] > 0.0)) continue;
    const double y = std::log10(c.adev[j]);
    n += 1;
    sx += lj;
    sy += y;
    sxx += lj * lj;
    sxy += lj * y;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || !(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / den;
}

}  // namespace

AllanParameters ReadAllanParameters(const AllanCurve& c, const AllanOptions& options) {
  const std::string err = options.Validate();
  if (!err.empty()) throw std::invalid_argument("Allan options: " + err);
  if (c.tau.empty() || c.adev.size() != c.tau.size() || c.clusters.size() != c.tau.size())
    throw std::invalid_argument("Allan parameters: empty or inconsistent curve");
  AllanParameters p;
  const std::size_t n = c.tau.size();
  // The minimum over the positive points; a curve of zeros is a constant series.
  std::size_t i_min = n;
  for (std::size_t i = 0; i < n; ++i)
    if (c.adev[i] > 0.0 && (i_min == n || c.adev[i] < c.adev[i_min])) i_min = i;
  if (i_min == n) {
    p.constant = p.white_identified = p.rate_rw_identified = p.bias_identified = true;
    return p;
  }
  p.adev_min = c.adev[i_min];
  p.tau_min = c.tau[i_min];
  p.bias_instability = p.adev_min / BiasInstabilityFactor();

  std::vector<double> slope(n);
  for (std::size_t i = 0; i < n; ++i) slope[i] = LocalSlope(c, i, options.slope_window_decades);

  // A line of fixed slope a fitted in log space: log(L) = sum w (log adev - a log tau) / sum w,
  // w = 1 / (relative error)^2, the inverse variance of log(adev). Returns the line's value at
  // tau = 1 s; in the region [lo, hi] of the points taken.
  auto fit = [&](double a, bool left, double* value, double* lo, double* hi, int* count) {
    double sw = 0, swy = 0;
    *count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (left ? i > i_min : i < i_min) continue;
      if (!(c.adev[i] > 0.0) || !(std::abs(slope[i] - a) <= options.slope_tolerance)) continue;
      const double e = c.RelativeError(i);
      if (!std::isfinite(e)) continue;
      const double w = 1.0 / (e * e);
      sw += w;
      swy += w * (std::log(c.adev[i]) - a * std::log(c.tau[i]));
      if (*count == 0) *lo = c.tau[i];
      *hi = c.tau[i];
      ++*count;
    }
    if (*count > 0) *value = std::exp(swy / sw);
    return *count >= options.min_region_points;
  };

  // White noise: adev = N / sqrt(tau), so the line at tau = 1 s is N.
  double line1 = 0.0;
  p.white_identified = fit(-0.5, true, &line1, &p.white_tau_min, &p.white_tau_max, &p.white_points);
  if (p.white_identified) {
    p.white = line1;
  } else {
    // Every term adds variance, so adev sqrt(tau) >= N at every tau: the smallest is a bound.
    p.white = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      if (c.adev[i] > 0.0) p.white = std::min(p.white, c.adev[i] * std::sqrt(c.tau[i]));
  }

  // The minimum is a bias instability (a flat region) only inside the curve and only if it is
  // above the white-noise line by more than twice its sampling error (else it is the white
  // noise's last, noisy point); without a white region, if the curve rises again beyond it.
  const bool interior = i_min > 0 && i_min + 1 < n;
  const double e_min = c.RelativeError(i_min);
  if (interior && p.white_identified) {
    p.bias_identified = p.adev_min > p.white / std::sqrt(p.tau_min) * (1.0 + 2.0 * e_min);
  } else if (interior) {
    for (std::size_t i = i_min + 1; i < n; ++i)
      if (c.adev[i] > p.adev_min * (1.0 + 2.0 * c.RelativeError(i))) p.bias_identified = true;
  }

  // Rate random walk: adev = K sqrt(tau / 3), so the +1/2 line at 1 s is K / sqrt(3) and K is
  // its value at tau = 3 s. Only right of a genuine minimum.
  double k_line1 = 0.0;
  if (p.bias_identified)
    p.rate_rw_identified =
        fit(0.5, false, &k_line1, &p.rate_rw_tau_min, &p.rate_rw_tau_max, &p.rate_rw_points);
  else
    p.rate_rw_points = 0;
  if (p.rate_rw_identified) {
    p.rate_rw = k_line1 * std::sqrt(3.0);
  } else {
    p.rate_rw = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      if (c.adev[i] > 0.0) p.rate_rw = std::min(p.rate_rw, c.adev[i] * std::sqrt(3.0 / c.tau[i]));
  }
  return p;
}

}  // namespace seanav::eval
