#include "seanav/core/imu_faults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace seanav {
namespace {

double Axis(const ImuSample& s, int a) { return a < 3 ? s.w_b(a) : s.f_b(a - 3); }

}  // namespace

std::string ImuFaultOptions::Validate() const {
  if (nominal_interval < 0) return "nominal_interval must be >= 0 ns (0: the median step)";
  if (!(gap_factor > 1.0) || !std::isfinite(gap_factor)) return "gap_factor must be > 1";
  if (stuck_min_rows < 2) return "stuck_min_rows must be >= 2";
  if (saturation_min_rows < 1) return "saturation_min_rows must be >= 1";
  if (!(gyro_range >= 0.0) || !(accel_range >= 0.0) || !std::isfinite(gyro_range) ||
      !std::isfinite(accel_range))
    return "gyro_range and accel_range must be finite and >= 0 (0: not known)";
  return {};
}

std::size_t ImuFaultReport::Count(ImuFaultType type) const {
  return static_cast<std::size_t>(std::count_if(
      faults.begin(), faults.end(), [type](const ImuFault& f) { return f.type == type; }));
}

ImuFaultReport DetectImuFaults(const std::vector<ImuSample>& rows, TimeNs t_start,
                               const ImuFaultOptions& o) {
  if (const std::string e = o.Validate(); !e.empty())
    throw std::invalid_argument("DetectImuFaults: " + e);
  ImuFaultReport rep;
  if (rows.empty()) return rep;
  std::vector<TimeNs> steps(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    steps[k] = rows[k].t - (k == 0 ? t_start : rows[k - 1].t);
    if (steps[k] <= 0)
      throw std::invalid_argument("DetectImuFaults: row " + std::to_string(k + 1) +
                                  ": time does not increase");
  }
  rep.nominal_interval = o.nominal_interval;
  if (rep.nominal_interval == 0) {
    std::vector<TimeNs> s = steps;
    std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
    rep.nominal_interval = s[s.size() / 2];
  }
  const double nominal = static_cast<double>(rep.nominal_interval);

  std::vector<ImuFault> gaps, runs;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (static_cast<double>(steps[k]) <= o.gap_factor * nominal) continue;
    ImuFault f;
    f.type = ImuFaultType::kGap;
    f.start = rows[k].t - steps[k];
    f.end = rows[k].t;
    f.row = k;
    f.rows = static_cast<std::size_t>(
        std::max(0.0, std::round(static_cast<double>(steps[k]) / nominal) - 1.0));
    gaps.push_back(f);
  }

  for (int a = 0; a < 6; ++a) {
    const double range = a < 3 ? o.gyro_range : o.accel_range;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const ImuSample& s : rows) {
      lo = std::min(lo, Axis(s, a));
      hi = std::max(hi, Axis(s, a));
    }
    const auto saturated = [&](double v) {
      // Without a range: the extremes of an axis that varies at all.
      return range > 0.0 ? std::abs(v) >= range : (lo < hi && (v == lo || v == hi));
    };
    std::size_t k = 0;
    while (k < rows.size()) {
      const double v = Axis(rows[k], a);
      std::size_t e = k + 1;
      while (e < rows.size() && Axis(rows[e], a) == v) ++e;
      const std::size_t n = e - k;
      ImuFault f;
      f.axis = a;
      f.start = rows[k].t;
      f.end = rows[e - 1].t;
      f.row = k;
      f.rows = n;
      f.value = v;
      if (saturated(v) && n >= static_cast<std::size_t>(o.saturation_min_rows) &&
          (range > 0.0 || n >= 2)) {
        // Without a range a single row at the extreme is no sign of clipping: two are needed.
        f.type = ImuFaultType::kSaturated;
        runs.push_back(f);
      } else if (n >= static_cast<std::size_t>(o.stuck_min_rows)) {
        bool others_vary = false;
        for (int b = 0; b < 6 && !others_vary; ++b) {
          if (b == a) continue;
          for (std::size_t j = k + 1; j < e && !others_vary; ++j)
            others_vary = Axis(rows[j], b) != Axis(rows[k], b);
        }
        if (others_vary) {
          f.type = ImuFaultType::kStuck;
          runs.push_back(f);
        }
      }
      k = e;
    }
  }
  rep.faults = gaps;
  rep.faults.insert(rep.faults.end(), runs.begin(), runs.end());
  std::stable_sort(rep.faults.begin(), rep.faults.end(), [](const ImuFault& x, const ImuFault& y) {
    if (x.row != y.row) return x.row < y.row;
    return x.type == ImuFaultType::kGap && y.type != ImuFaultType::kGap;
  });
  return rep;
}

std::string ImuGapOptions::Validate() const {
  if (!(factor > 1.0) || !std::isfinite(factor)) return "imu_gap_factor must be > 1";
  if (!(rate_sigma >= 0.0) || !std::isfinite(rate_sigma) || !(specific_force_sigma >= 0.0) ||
      !std::isfinite(specific_force_sigma))
    return "imu gap sigmas must be finite and >= 0";
  return {};
}

std::vector<ImuIncrement> SplitImuGap(const ImuIncrement& inc, TimeNs nominal,
                                      const ImuGapOptions& o) {
  if (nominal <= 0 || static_cast<double>(inc.dt) <= o.factor * static_cast<double>(nominal))
    return {inc};
  std::vector<ImuIncrement> out;
  for (TimeNs done = 0; done < inc.dt; done += nominal)
    out.push_back(inc.Part(std::min(nominal, inc.dt - done)));
  return out;
}

const char* ImuFaultName(ImuFaultType type) {
  switch (type) {
    case ImuFaultType::kGap:
      return "gap";
    case ImuFaultType::kSaturated:
      return "saturated";
    case ImuFaultType::kStuck:
      return "stuck";
  }
  return "?";
}

const char* ImuAxisName(int axis) {
  static const char* const kNames[] = {"gyro_x",  "gyro_y",  "gyro_z",
                                       "accel_x", "accel_y", "accel_z"};
  return axis >= 0 && axis < 6 ? kNames[axis] : "-";
}

std::string FormatImuFault(const ImuFault& f, TimeNs t0) {
  char buf[200];
  const double a = NsToSeconds(f.start - t0), b = NsToSeconds(f.end - t0);
  if (f.type == ImuFaultType::kGap) {
    std::snprintf(buf, sizeof buf, "gap: %.3f s from %.3f s to %.3f s, %zu samples missing", b - a,
                  a, b, f.rows);
  } else {
    std::snprintf(buf, sizeof buf, "%s %s: %zu rows from %.3f s to %.3f s at %.9g %s",
                  ImuFaultName(f.type), ImuAxisName(f.axis), f.rows, a, b, f.value,
                  f.axis < 3 ? "rad/s" : "m/s^2");
  }
  return buf;
}

}  // namespace seanav
