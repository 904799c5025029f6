// Time inside seanav is int64 nanoseconds (keys, ordering, exact comparisons); seconds as double
// only at file and display edges (docs/conventions.md).
#pragma once

#include <cmath>
#include <cstdint>

namespace seanav {

using TimeNs = std::int64_t;  ///< ns since the data set's epoch (its t_s = 0)

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// Seconds (double) to ns, rounded to the nearest ns.
inline TimeNs SecondsToNs(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }
/// ns to seconds (double). Whole seconds and the ns remainder are converted apart, so the
/// result is within one rounding of t * 1e-9 for any t.
inline double NsToSeconds(TimeNs t) {
  return static_cast<double>(t / kNsPerSecond) + static_cast<double>(t % kNsPerSecond) * 1e-9;
}

}  // namespace seanav
