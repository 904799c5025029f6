// GNSS outages found in a data set's fixes, and the estimate's errors inside each
// (docs/metrics.md).
#pragma once

#include <cstddef>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/time.h"
#include "seanav/eval/errors.h"

namespace seanav::eval {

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

}  // namespace seanav::eval
