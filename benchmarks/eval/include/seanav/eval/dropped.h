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

/// An outage schedule on a log's GNSS span, as published benchmarks of real logs give it: the
/// first outage starts `start_s` after the first fix, outages of `length_s` follow every
/// `spacing_s` (start to start) and the last ends at least `end_margin_s` before the last fix.
struct OutageSchedule {
  double start_s = 40.0;
  double length_s = 15.0;
  double spacing_s = 45.0;
  double end_margin_s = 30.0;
  /// "" if usable, else what is wrong (a length <= 0, a spacing below the length, ...).
  std::string Validate() const;
};

/// The schedule's windows on the data set's time base, between the first and the last GNSS
/// epoch (s, on that base; the first may precede the data set's t = 0). Throws
/// std::invalid_argument if the schedule is invalid or no outage fits.
std::vector<DropWindow> ScheduleDropWindows(const OutageSchedule& schedule, double first_fix_s,
                                            double last_fix_s);

/// "START:LEN,..." of the windows (s, 3 decimals): what seanav-run --drop-gnss takes.
std::string FormatDropWindows(const std::vector<DropWindow>& windows);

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
  std::size_t fixes = 0;     ///< dropped fixes scored
  std::size_t missing = 0;   ///< dropped fixes with no estimate within one IMU step of their time
  std::size_t unscored = 0;  ///< dropped fixes of a quality not scored (DropScoreOptions)
  double max_horizontal = 0.0;  ///< m (NaN if fixes == 0)
  double rms_horizontal = 0.0;  ///< m
  double max_3d = 0.0;          ///< m
  TimeNs t_max = 0;             ///< when the largest horizontal error occurred
};

struct DropScoreOptions {
  /// Score only the withheld fixes of these quality flags (GnssFix::quality; RTKLIB's Q, 1 for
  /// a fixed RTK solution); empty: every withheld fix. A float or single fix is metres off, and
  /// would score the fix rather than the estimate. The others are withheld all the same.
  std::vector<int> qualities;
};

/// Scores the trajectory's dense output (its epochs when it has none) against the dropped
/// fixes of each window. `dataset` gives the Earth model, the lever arm and the latency. The
/// estimate at a fix's time of validity is interpolated between the two states around it
/// (position and velocity linearly, attitude by slerp), both within one IMU step; a fix with no
/// state within one IMU step is `missing`. A trajectory with lever_arm or time_offset blocks is
/// scored with its own estimates of them (the last epoch's at or before each fix): the antenna
/// at the recorded lever arm plus the correction, the fix at stamp - latency - dt.
std::vector<DropScore> ScoreDroppedFixes(const Trajectory& t, const Dataset& dataset,
                                         const DroppedFixes& dropped,
                                         const std::vector<DropWindow>& windows,
                                         const DropScoreOptions& options = {});

}  // namespace seanav::eval
