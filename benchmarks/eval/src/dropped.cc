#include "seanav/eval/dropped.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

std::string OutageSchedule::Validate() const {
  if (!(std::isfinite(start_s) && std::isfinite(length_s) && std::isfinite(spacing_s) &&
        std::isfinite(end_margin_s)))
    return "outage schedule: every figure must be finite";
  if (!(length_s > 0.0)) return "outage schedule: length_s must be > 0";
  if (!(spacing_s >= length_s))
    return "outage schedule: spacing_s (start to start) must be >= length_s";
  if (start_s < 0.0 || end_margin_s < 0.0)
    return "outage schedule: start_s and end_margin_s must be >= 0";
  return "";
}

std::vector<DropWindow> ScheduleDropWindows(const OutageSchedule& s, double first_fix_s,
                                            double last_fix_s) {
  if (const std::string e = s.Validate(); !e.empty()) throw std::invalid_argument(e);
  std::vector<DropWindow> w;
  const double end = last_fix_s - s.end_margin_s;
  for (int k = 0;; ++k) {
    const double a = first_fix_s + s.start_s + k * s.spacing_s;
    if (a + s.length_s > end + 1e-9) break;
    w.push_back({SecondsToNs(a), SecondsToNs(s.length_s)});
  }
  if (w.empty()) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "outage schedule: no outage fits between %.3f s (first fix + %.3g s) and %.3f s "
                  "(last fix - %.3g s)",
                  first_fix_s + s.start_s, s.start_s, end, s.end_margin_s);
    throw std::invalid_argument(buf);
  }
  return w;
}

std::string FormatDropWindows(const std::vector<DropWindow>& windows) {
  std::string out;
  char buf[64];
  for (const DropWindow& w : windows) {
    std::snprintf(buf, sizeof buf, "%s%.3f:%.3f", out.empty() ? "" : ",", NsToSeconds(w.start),
                  NsToSeconds(w.length));
    out += buf;
  }
  return out;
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
                                         const std::vector<DropWindow>& windows,
                                         const DropScoreOptions& options) {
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
  step = std::max<TimeNs>(step, 1);
  const TimeNs latency = SecondsToNs(dataset.info.gnss.latency);
  std::vector<DropScore> out(windows.size());
  std::vector<double> sum2(windows.size(), 0.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    out[i].window = windows[i];
    out[i].max_horizontal = out[i].rms_horizontal = out[i].max_3d = NAN;
  }
  // An estimate with lever_arm or time_offset blocks is scored with its own corrections: the
  // antenna at the recorded lever arm plus the estimated one, the fix at its validity on the
  // IMU's timeline (stamp - latency - dt), both from the last epoch at or before the fix (a
  // filter's estimate then, a smoother's one static value).
  const bool lever = t.layout.Has("lever_arm"), offset = t.layout.Has("time_offset");
  const auto correction = [&](TimeNs at, Eigen::Vector3d* dl, TimeNs* dt) {
    dl->setZero();
    *dt = 0;
    if ((!lever && !offset) || t.epochs.empty()) return;
    auto e = std::upper_bound(t.epochs.begin(), t.epochs.end(), at,
                              [](TimeNs x, const EstimateEpoch& ep) { return x < ep.t; });
    if (e != t.epochs.begin()) --e;
    if (e->calibration.size() != t.layout.dim() - kErrorStateDim) return;
    if (lever) *dl = e->calibration.segment<3>(t.layout.Offset("lever_arm") - kErrorStateDim);
    if (offset) *dt = SecondsToNs(e->calibration(t.layout.Offset("time_offset") - kErrorStateDim));
  };
  for (std::size_t k = 0; k < dropped.dropped.size(); ++k) {
    const GnssFix& f = dropped.dropped[k];
    DropScore& s = out[dropped.window[k]];
    if (!options.qualities.empty() && std::find(options.qualities.begin(), options.qualities.end(),
                                                f.quality) == options.qualities.end()) {
      ++s.unscored;
      continue;
    }
    Eigen::Vector3d dl;
    TimeNs dt_offset = 0;
    correction(f.t - latency, &dl, &dt_offset);
    const TimeNs at = f.t - latency - dt_offset;
    const auto it = std::lower_bound(states.begin(), states.end(), at,
                                     [](const StateEstimate& e, TimeNs x) { return e.t < x; });
    const StateEstimate* after = it != states.end() && it->t - at <= step ? &*it : nullptr;
    const StateEstimate* before =
        it != states.begin() && at - std::prev(it)->t <= step ? &*std::prev(it) : nullptr;
    if (after == nullptr && before == nullptr) {
      ++s.missing;
      continue;
    }
    StateEstimate e = after ? *after : *before;
    if (after && before && after->t > before->t && after->t != at) {
      // Between two states: linear in position and velocity, slerp in attitude.
      const double u =
          static_cast<double>(at - before->t) / static_cast<double>(after->t - before->t);
      e.t = at;
      e.pos.lat = before->pos.lat + u * (after->pos.lat - before->pos.lat);
      e.pos.lon = before->pos.lon + u * (after->pos.lon - before->pos.lon);
      e.pos.h = before->pos.h + u * (after->pos.h - before->pos.h);
      e.v_n = before->v_n + u * (after->v_n - before->v_n);
      e.q_nb = before->q_nb.slerp(u, after->q_nb);
    }
    const NominalState x = FromEstimate(earth, e);
    const Eigen::Vector3d y =
        LinearizeGnssPosition(earth, x.nav, dataset.info.gnss.lever_arm_b + dl, f.pos).y;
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
