#include "seanav/logs/gnss_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seanav/core/earth.h"

namespace seanav::logs {

namespace {

struct Pair {
  std::size_t k;       ///< the pair's first fix (in the list of fixes with a velocity)
  Eigen::Vector2d dp;  ///< horizontal displacement, NED at the first fix (m)
};

}  // namespace

std::string VelocityLatencyEstimate::Describe() const {
  char buf[256];
  if (!found) {
    std::snprintf(buf, sizeof buf,
                  "not estimated: %zu moving epoch pairs (too few to tell the velocities' "
                  "time of validity)",
                  pairs);
  } else {
    std::snprintf(buf, sizeof buf,
                  "%.3f s from %zu moving epoch pairs (displacement minus integrated velocity: "
                  "horizontal RMS %.4f m at 0 s, %.4f m at the estimate)",
                  latency_s, pairs, rms_at_zero_m, rms_at_estimate_m);
  }
  return buf;
}

VelocityLatencyEstimate EstimateVelocityLatency(const std::vector<GnssFix>& fixes,
                                                const VelocityLatencyOptions& o) {
  VelocityLatencyEstimate out;
  std::vector<const GnssFix*> f;
  for (const GnssFix& x : fixes)
    if (x.has_velocity) f.push_back(&x);
  if (f.size() < 3) return out;
  std::vector<double> t(f.size()), steps;
  for (std::size_t i = 0; i < f.size(); ++i) t[i] = NsToSeconds(f[i]->t - f[0]->t);
  for (std::size_t i = 1; i < f.size(); ++i) steps.push_back(t[i] - t[i - 1]);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (!(median > 0.0)) return out;

  std::vector<Pair> pairs;
  for (std::size_t k = 0; k + 1 < f.size(); ++k) {
    if (steps[k] > o.max_interval_factor * median) continue;
    const double speed = 0.5 * (f[k]->v_n.head<2>().norm() + f[k + 1]->v_n.head<2>().norm());
    if (speed < o.min_speed_m_s) continue;
    pairs.push_back({k, earth::NedDifference(f[k + 1]->pos, f[k]->pos).head<2>()});
  }
  out.pairs = pairs.size();
  if (pairs.size() < o.min_pairs) return out;

  // v(s): the velocities valid at t_i - L, linearly interpolated (the nearest at the ends).
  const auto velocity = [&](double s, double L) -> Eigen::Vector2d {
    const double q = s + L;  // the stamp whose velocity is valid at s
    if (q <= t.front()) return f.front()->v_n.head<2>();
    if (q >= t.back()) return f.back()->v_n.head<2>();
    const std::size_t j =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), q) - t.begin());
    const double a = (q - t[j - 1]) / (t[j] - t[j - 1]);
    return (1.0 - a) * f[j - 1]->v_n.head<2>() + a * f[j]->v_n.head<2>();
  };
  // The integral over [t_k, t_{k+1}] of the piecewise linear v: trapezoids between the
  // interval's ends and the validity times inside it (exact).
  const auto cost = [&](double L) {
    double sum = 0.0;
    for (const Pair& p : pairs) {
      const double a = t[p.k], b = t[p.k + 1];
      std::vector<double> knots{a};
      // Stamps t_i with a < t_i - L < b.
      for (auto it = std::upper_bound(t.begin(), t.end(), a + L); it != t.end() && *it - L < b;
           ++it)
        knots.push_back(*it - L);
      knots.push_back(b);
      Eigen::Vector2d integral = Eigen::Vector2d::Zero();
      for (std::size_t i = 1; i < knots.size(); ++i)
        integral +=
            0.5 * (velocity(knots[i - 1], L) + velocity(knots[i], L)) * (knots[i] - knots[i - 1]);
      sum += (p.dp - integral).squaredNorm();
    }
    return sum / static_cast<double>(pairs.size());
  };
  // A scan in 1 ms steps over [0, hi], then a parabola through the smallest and its neighbours.
  const double hi = std::min(o.max_latency_s, 2.0 * median);
  const double step = 1e-3;
  double best_L = 0.0, best = cost(0.0);
  out.rms_at_zero_m = std::sqrt(best);
  const int n = static_cast<int>(std::floor(hi / step));
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    c[static_cast<std::size_t>(i)] = cost(i * step);
    if (c[static_cast<std::size_t>(i)] < best) {
      best = c[static_cast<std::size_t>(i)];
      best_L = i * step;
    }
  }
  const int ib = static_cast<int>(std::lround(best_L / step));
  if (ib > 0 && ib < n) {
    const double c0 = c[static_cast<std::size_t>(ib - 1)], c1 = c[static_cast<std::size_t>(ib)],
                 c2 = c[static_cast<std::size_t>(ib + 1)];
    const double den = c0 - 2.0 * c1 + c2;
    if (den > 0.0) best_L += step * 0.5 * (c0 - c2) / den;
  }
  out.found = true;
  out.latency_s = best_L;
  out.rms_at_estimate_m = std::sqrt(cost(best_L));
  return out;
}

}  // namespace seanav::logs
