#include "seanav/core/stationarity.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace seanav {

StationarityOptions StationarityOptions::ForPlatform(Platform p) {
  StationarityOptions o;
  switch (p) {
    case Platform::kLand:
      break;
    case Platform::kVessel:
      o.gyro_threshold_rad_s = 0.002;
      o.accel_threshold_m_s2 = 0.02;
      o.imu_only = false;
      break;
    case Platform::kUnknown:
      o.imu_only = false;
      break;
  }
  return o;
}

std::string StationarityOptions::Validate() const {
  if (!(window_s > 0.0) || window_s > 60.0) return "stationarity window must be in (0, 60] s";
  if (!(block_s > 0.0) || block_s > window_s / 2.0)
    return "stationarity block must be in (0, window / 2] s";
  if (!(gyro_threshold_rad_s >= 0.0) || !std::isfinite(gyro_threshold_rad_s))
    return "stationarity gyro threshold must be >= 0 rad/s";
  if (!(accel_threshold_m_s2 >= 0.0) || !std::isfinite(accel_threshold_m_s2))
    return "stationarity accelerometer threshold must be >= 0 m/s^2";
  if (!(gnss_speed_threshold_m_s >= 0.0) || !std::isfinite(gnss_speed_threshold_m_s))
    return "stationarity GNSS speed threshold must be >= 0 m/s";
  if (!(gnss_max_age_s >= 0.0) || !std::isfinite(gnss_max_age_s))
    return "stationarity GNSS age must be >= 0 s";
  return {};
}

namespace {

// Norm of the per-axis standard deviations of a set of 3-vectors.
double SpreadNorm(const std::vector<Eigen::Vector3d>& v) {
  if (v.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : v) mean += x;
  mean /= static_cast<double>(v.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : v) var += (x - mean).cwiseAbs2();
  var /= static_cast<double>(v.size() - 1);
  return std::sqrt(var.sum());
}

}  // namespace

std::vector<RestWindow> DetectRest(const Dataset& d, const StationarityOptions& o) {
  if (const std::string e = o.Validate(); !e.empty())
    throw std::invalid_argument("stationarity: " + e);
  std::vector<RestWindow> out;
  if (d.imu.size() < 2) return out;
  // The thresholds are at least what the IMU's own white noise gives the block means: 3 times
  // the expected spread norm, sqrt(3) N / sqrt(block) (a consumer accelerometer at rest,
  // 4.2e-3 m/s^2/sqrt(Hz), spreads its 0.1 s means by 0.023 m/s^2, beyond the vessel's 0.02).
  const double noise_spread = 3.0 * std::sqrt(3.0 / o.block_s);
  const double gyro_threshold =
      std::max(o.gyro_threshold_rad_s, noise_spread * d.info.imu_noise.gyro_noise);
  const double accel_threshold =
      std::max(o.accel_threshold_m_s2, noise_spread * d.info.imu_noise.accel_noise);
  const TimeNs window = SecondsToNs(o.window_s), block = SecondsToNs(o.block_s);
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  const TimeNs max_age = SecondsToNs(o.gnss_max_age_s);
  const TimeNs vel_latency = SecondsToNs(d.info.gnss.VelocityLatency());
  // GNSS velocities at their times of validity, with their largest sigma.
  struct Speed {
    TimeNs t;
    Eigen::Vector3d v;
    double sigma;
  };
  std::vector<Speed> speeds;
  for (const GnssFix& f : d.gnss)
    if (f.has_velocity) speeds.push_back({f.t - vel_latency, f.v_n, f.sigma_vel.maxCoeff()});
  std::stable_sort(speeds.begin(), speeds.end(),
                   [](const Speed& a, const Speed& b) { return a.t < b.t; });

  std::size_t i = 0;  // first row of the current window
  TimeNs t_prev = d.info.initial.t;
  while (i < d.imu.size() && d.imu[i].t <= t_prev) ++i;
  for (TimeNs a = t_prev; i < d.imu.size(); a += window) {
    const TimeNs b = a + window;
    if (b > d.imu.back().t) break;
    // The rows in (a, b] and their block means.
    std::vector<Eigen::Vector3d> bw, bf;
    Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_w2 = Eigen::Vector3d::Zero();
    Eigen::Vector3d blk_w = Eigen::Vector3d::Zero(), blk_f = Eigen::Vector3d::Zero();
    int rows = 0, in_block = 0;
    bool gap = false;
    TimeNs block_end = a + block;
    TimeNs last = i > 0 ? d.imu[i - 1].t : d.info.initial.t;
    for (; i < d.imu.size() && d.imu[i].t <= b; ++i) {
      const ImuSample& s = d.imu[i];
      if (s.t - last > 3 * nominal) gap = true;
      last = s.t;
      sum_w += s.w_b;
      sum_w2 += s.w_b.cwiseAbs2();
      ++rows;
      blk_w += s.w_b;
      blk_f += s.f_b;
      ++in_block;
      if (s.t >= block_end) {
        bw.push_back(blk_w / in_block);
        bf.push_back(blk_f / in_block);
        blk_w.setZero();
        blk_f.setZero();
        in_block = 0;
        while (block_end <= s.t) block_end += block;
      }
    }
    if (in_block > 0) {
      bw.push_back(blk_w / in_block);
      bf.push_back(blk_f / in_block);
    }
    if (gap || rows < 2 || bw.size() < 2) continue;
    RestWindow r;
    r.t_start = a;
    r.t_end = b;
    r.rows = rows;
    r.sigma_w = SpreadNorm(bw);
    r.sigma_f = SpreadNorm(bf);
    if (r.sigma_w > gyro_threshold || r.sigma_f > accel_threshold) continue;
    // The GNSS fixes valid in (a, b], else the last one up to max_age before it.
    // The mean velocity of the fixes valid in (a, b], else the last one up to max_age before it.
    auto it = std::upper_bound(speeds.begin(), speeds.end(), a,
                               [](TimeNs t, const Speed& s) { return t < s.t; });
    Eigen::Vector3d v_sum = Eigen::Vector3d::Zero();
    double sigma = 0.0;
    int n_fix = 0;
    for (auto j = it; j != speeds.end() && j->t <= b; ++j, ++n_fix) {
      v_sum += j->v;
      sigma = std::max(sigma, j->sigma);
    }
    if (n_fix == 0 && it != speeds.begin() && a - std::prev(it)->t <= max_age) {
      v_sum = std::prev(it)->v;
      sigma = std::prev(it)->sigma;
      n_fix = 1;
    }
    const bool any = n_fix > 0;
    bool rest = o.imu_only, still = o.imu_only;
    if (any) {
      const double speed = (v_sum / n_fix).norm();
      rest = speed <= o.gnss_speed_threshold_m_s;
      still = speed <= std::max(o.gnss_speed_threshold_m_s, 4.0 * sigma / std::sqrt(n_fix));
    }
    if (!still) continue;
    r.rest = rest;
    r.gnss_confirmed = any;
    const double n = rows;
    r.mean_w_b = sum_w / n;
    const Eigen::Vector3d var = (sum_w2 / n - r.mean_w_b.cwiseAbs2()).cwiseMax(0.0) * (n / (n - 1));
    r.var_mean_w_b = var / n;
    out.push_back(r);
  }
  // A rest window's neighbours must be at rest too: at the ends of a stay a vehicle or hull
  // already creeps, slower than the GNSS resolves (a ship gathering way at 0.03 m/s^2 passes
  // 0.09 m/s in the window before its GNSS speed exceeds 0.1 m/s).
  std::vector<bool> keep(out.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    const bool before = k > 0 && out[k - 1].rest && out[k - 1].t_end == out[k].t_start;
    const bool after = k + 1 < out.size() && out[k + 1].rest && out[k + 1].t_start == out[k].t_end;
    keep[k] = out[k].rest && before && after;
  }
  for (std::size_t k = 0; k < out.size(); ++k) out[k].rest = keep[k];
  return out;
}

}  // namespace seanav
