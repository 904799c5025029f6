#include "seanav/eval/dropped.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "seanav/core/earth_model.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/state.h"

namespace seanav::eval {

std::vector<DropWindow> ParseDropWindows(const std::string& spec) {
  std::vector<DropWindow> w;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    double a = 0.0, b = 0.0;
    char colon = 0, rest = 0;
    if (std::sscanf(item.c_str(), "%lf%c%lf%c", &a, &colon, &b, &rest) != 3 || colon != ':' ||
        !std::isfinite(a) || !std::isfinite(b))
      throw std::invalid_argument("drop window '" + item + "': expected START:LEN in seconds");
    if (b <= 0.0) throw std::invalid_argument("drop window '" + item + "': LEN must be > 0");
    const DropWindow x{SecondsToNs(a), SecondsToNs(b)};
    if (!w.empty() && x.start < w.back().start + w.back().length)
      throw std::invalid_argument("drop window '" + item +
                                  "': windows must be in time order and not overlap");
    w.push_back(x);
  }
  if (w.empty()) throw std::invalid_argument("drop windows: none given (START:LEN,...)");
  return w;
}

DroppedFixes DropGnss(const std::vector<GnssFix>& gnss, const std::vector<DropWindow>& windows) {
  DroppedFixes d;
  for (const GnssFix& f : gnss) {
    std::size_t k = windows.size();
    for (std::size_t i = 0; i < windows.size(); ++i)
      if (windows[i].Contains(f.t)) k = i;
    if (k == windows.size()) {
      d.kept.push_back(f);
    } else {
      d.dropped.push_back(f);
      d.window.push_back(k);
    }
  }
  return d;
}

std::vector<DropScore> ScoreDroppedFixes(const Trajectory& t, const Dataset& dataset,
                                         const DroppedFixes& dropped,
                                         const std::vector<DropWindow>& windows) {
  const EarthModel earth(dataset.info.earth);
  // The states to score: the dense output, else the epochs.
  std::vector<StateEstimate> from_epochs;
  if (t.dense.empty())
    for (const EstimateEpoch& e : t.epochs) from_epochs.push_back(e);
  const std::vector<StateEstimate>& states = t.dense.empty() ? from_epochs : t.dense;
  // One IMU step: how far from a fix's time an estimate may be.
  TimeNs step = 0;
  if (dataset.imu.size() > 1)
    step = (dataset.imu.back().t - dataset.imu.front().t) /
           static_cast<TimeNs>(dataset.imu.size() - 1);
  const TimeNs latency = SecondsToNs(dataset.info.gnss.latency);
  std::vector<DropScore> out(windows.size());
  std::vector<double> sum2(windows.size(), 0.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    out[i].window = windows[i];
    out[i].max_horizontal = out[i].rms_horizontal = out[i].max_3d = NAN;
  }
  for (std::size_t k = 0; k < dropped.dropped.size(); ++k) {
    const GnssFix& f = dropped.dropped[k];
    DropScore& s = out[dropped.window[k]];
    const TimeNs at = f.t - latency;
    const auto it = std::lower_bound(states.begin(), states.end(), at,
                                     [](const StateEstimate& e, TimeNs x) { return e.t < x; });
    const StateEstimate* best = nullptr;
    if (it != states.end()) best = &*it;
    if (it != states.begin() && (best == nullptr || at - std::prev(it)->t < best->t - at))
      best = &*std::prev(it);
    if (best == nullptr || std::llabs(best->t - at) > std::max<TimeNs>(step, 1)) {
      ++s.missing;
      continue;
    }
    const NominalState x = FromEstimate(earth, *best);
    const Eigen::Vector3d y =
        LinearizeGnssPosition(earth, x.nav, dataset.info.gnss.lever_arm_b, f.pos).y;
    const double h = y.head<2>().norm();
    if (s.fixes == 0 || h > s.max_horizontal) {
      s.max_horizontal = h;
      s.t_max = f.t;
    }
    s.max_3d = s.fixes == 0 ? y.norm() : std::max(s.max_3d, y.norm());
    sum2[dropped.window[k]] += h * h;
    ++s.fixes;
  }
  for (std::size_t i = 0; i < windows.size(); ++i)
    if (out[i].fixes > 0) out[i].rms_horizontal = std::sqrt(sum2[i] / out[i].fixes);
  return out;
}

}  // namespace seanav::eval
