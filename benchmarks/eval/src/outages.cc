#include "seanav/eval/outages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common.h"

namespace seanav::eval {

using namespace internal;

std::vector<Outage> FindOutages(const std::vector<TimeNs>& fix_times, TimeNs nominal_interval,
                                double factor) {
  if (nominal_interval <= 0) {
    throw std::invalid_argument("metrics: the nominal GNSS interval must be > 0 ns, got " +
                                std::to_string(nominal_interval));
  }
  if (!(factor > 0.0)) throw std::invalid_argument("metrics: outage factor must be > 0");
  const double threshold = factor * static_cast<double>(nominal_interval);
  std::vector<Outage> out;
  for (std::size_t i = 1; i < fix_times.size(); ++i) {
    const TimeNs dt = fix_times[i] - fix_times[i - 1];
    if (dt <= 0) {
      throw std::invalid_argument("metrics: fix times not strictly increasing at index " +
                                  std::to_string(i) + " (t = " + TimeText(fix_times[i]) + ")");
    }
    if (static_cast<double>(dt) > threshold) {
      Outage o;
      o.start = fix_times[i - 1];
      o.end = fix_times[i];
      o.duration_s = NsToSeconds(dt);
      o.max_horizontal = o.end_horizontal = kNaN;
      out.push_back(o);
    }
  }
  return out;
}

void ScoreOutages(const ErrorSeries& errors, std::vector<Outage>* outages) {
  const auto& ep = errors.epochs;
  for (std::size_t i = 1; i < ep.size(); ++i) {
    if (ep[i].t < ep[i - 1].t) {
      throw std::invalid_argument("metrics: error epochs not in time order at index " +
                                  std::to_string(i));
    }
  }
  const auto after = [&](TimeNs t) {  // first epoch with time > t
    return std::upper_bound(ep.begin(), ep.end(), t,
                            [](TimeNs x, const EpochError& e) { return x < e.t; });
  };
  const auto from = [&](TimeNs t) {  // first epoch with time >= t
    return std::lower_bound(ep.begin(), ep.end(), t,
                            [](const EpochError& e, TimeNs x) { return e.t < x; });
  };
  for (Outage& o : *outages) {
    // Strictly inside the gap: at the fix times themselves a filter's output is already updated.
    const auto first = after(o.start);
    const auto last = from(o.end);  // one past the last epoch with t < end
    o.epochs = static_cast<std::size_t>(last - first);
    o.max_horizontal = o.end_horizontal = kNaN;
    o.t_max = o.t_end_epoch = 0;
    if (o.epochs == 0) continue;
    for (auto it = first; it != last; ++it) {
      if (std::isfinite(it->horizontal) &&
          (!std::isfinite(o.max_horizontal) || it->horizontal > o.max_horizontal)) {
        o.max_horizontal = it->horizontal;
        o.t_max = it->t;
      }
    }
    o.end_horizontal = (last - 1)->horizontal;
    o.t_end_epoch = (last - 1)->t;
  }
}

std::vector<TimeNs> FixTimes(const std::vector<GnssFix>& gnss) {
  std::vector<TimeNs> t;
  t.reserve(gnss.size());
  for (const GnssFix& f : gnss) t.push_back(f.t);
  return t;
}

}  // namespace seanav::eval
