// Evaluation without truth (docs/metrics.md, "Scoring against dropped fixes"): GNSS fixes are
// withheld from the estimator in chosen windows, and the estimate is scored against them. On a
// real log with RTK fixes (cm) this measures dead reckoning through a gap without any truth.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/core/time.h"

namespace seanav::eval {

/// A window [start, start + length) on the data set's time base (t_s), ns.
struct DropWindow {
  TimeNs start = 0;
  TimeNs length = 0;
  bool Contains(TimeNs t) const { return t >= start && t < start + length; }
};

/// "START:LEN[,START:LEN...]" in seconds, e.g. "120:15,300:30". Throws std::invalid_argument
/// naming the bad item (not two numbers, a length <= 0, overlapping or unordered windows).
std::vector<DropWindow> ParseDropWindows(const std::string& spec);

/// Splits the fixes: those stamped inside a window are dropped (and returned), the rest kept.
struct DroppedFixes {
  std::vector<GnssFix> kept;
  std::vector<GnssFix> dropped;
  std::vector<std::size_t> window;  ///< dropped[i]'s window index
};
DroppedFixes DropGnss(const std::vector<GnssFix>& gnss, const std::vector<DropWindow>& windows);

/// One window's score: each dropped fix against the estimated antenna at the fix's time of
/// validity (stamp - latency), through the one GNSS position model (core/gnss_measurement.h,
/// y = z - h(x) in NED at the antenna). The fixes' own noise is in these errors (an RTK fix's
/// is centimetres).
struct DropScore {
  DropWindow window;
  std::size_t fixes = 0;    ///< dropped fixes scored
  std::size_t missing = 0;  ///< dropped fixes with no estimate within one IMU step of their time
  double max_horizontal = 0.0;  ///< m (NaN if fixes == 0)
  double rms_horizontal = 0.0;  ///< m
  double max_3d = 0.0;          ///< m
  TimeNs t_max = 0;             ///< when the largest horizontal error occurred
};

/// Scores the trajectory's dense output (its epochs when it has none) against the dropped
/// fixes of each window. `dataset` gives the Earth model, the lever arm and the latency.
std::vector<DropScore> ScoreDroppedFixes(const Trajectory& t, const Dataset& dataset,
                                         const DroppedFixes& dropped,
                                         const std::vector<DropWindow>& windows);

}  // namespace seanav::eval
