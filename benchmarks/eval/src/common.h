// Internal helpers shared by the evaluation's sources (not installed).
#pragma once

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/time.h"

namespace seanav::eval::internal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline std::string TimeText(TimeNs t) { return FormatTime(t) + " s"; }

/// Mean of the finite values, NaN if none.
inline double Mean(const std::vector<double>& v) {
  double s = 0.0;
  std::size_t n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / static_cast<double>(n) : kNaN;
}

inline std::size_t CountFinite(const std::vector<double>& v) {
  return static_cast<std::size_t>(
      std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
}

inline double ChiSquareQuantile(double dof, double p) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

inline void CheckConfidence(double c) {
  if (!(c > 0.0 && c < 1.0)) {
    throw std::invalid_argument("metrics: confidence must be in (0, 1), got " + std::to_string(c));
  }
}

}  // namespace seanav::eval::internal
