#include "seanav/logs/import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/so3.h"
#include "seanav/internal/imu_params_yaml.h"
#include "seanav/internal/yaml_reader.h"
#include "seanav/logs/rtklib_tag.h"

namespace seanav::logs {

namespace {

using Reader = internal::YamlReader<DataError>;
namespace fs = std::filesystem;

constexpr double kDeg = earth::kDegToRad;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty()) return base_dir;
  if (fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

// "YYYY-MM-DD hh:mm:ss.sss" (GPST) into ns since the GPS epoch.
bool ParseGpstText(const std::string& s, GpstNs* t) {
  int y, mo, d, h, mi;
  double sec;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%d %d:%d:%lf%c", &y, &mo, &d, &h, &mi, &sec, &tail) != 6)
    return false;
  if (y < 1980 || y > 2179) return false;  // int64 ns from 1980 (the .pos reader's limit)
  try {
    *t = GpstFromCalendar(y, mo, d, h, mi, sec);
  } catch (const std::invalid_argument&) {
    return false;
  }
  return true;
}

// Linear interpolation of an antenna fix at time `t` (GPST) between the epochs around it;
// the nearest epoch when t lies outside them.
GnssFix FixAt(const std::vector<PosEpoch>& e, GpstNs t) {
  if (t <= e.front().gpst) return e.front().fix;
  if (t >= e.back().gpst) return e.back().fix;
  const auto it = std::lower_bound(e.begin(), e.end(), t,
                                   [](const PosEpoch& p, GpstNs x) { return p.gpst < x; });
  const PosEpoch& b = *it;
  const PosEpoch& a = *(it - 1);
  const double s = static_cast<double>(t - a.gpst) / static_cast<double>(b.gpst - a.gpst);
  GnssFix f = a.fix;
  f.pos.lat = a.fix.pos.lat + s * (b.fix.pos.lat - a.fix.pos.lat);
  f.pos.lon = a.fix.pos.lon + s * (b.fix.pos.lon - a.fix.pos.lon);
  f.pos.h = a.fix.pos.h + s * (b.fix.pos.h - a.fix.pos.h);
  f.v_n = a.fix.v_n + s * (b.fix.v_n - a.fix.v_n);
  return f;
}

// The stamps (ns) replaced by local straight lines, sample index against time: for row i, the
// least-squares line through the rows within `window_s` / 2 of it on either side (by count, at
// the median step), inside its segment (the rows between gaps longer than 2.5 median steps, as
// ImuCsvReport counts them). The IMU's clock may drift against the logger's over minutes (the
// drive log's, by 40 ms from one straight line over its 549 s); over half a second it does not.
void RegularizeStamps(double window_s, double median_step_s, std::vector<GpstNs>* t,
                      ImportReport* rep) {
  const std::size_t n = t->size();
  if (n < 3 || !(median_step_s > 0.0)) return;
  const long half = std::max(1L, std::lround(0.5 * window_s / median_step_s));
  const GpstNs gap = SecondsToNs(2.5 * median_step_s);
  std::vector<GpstNs> out(n);
  double sum2 = 0.0, worst = 0.0;
  std::size_t a = 0;
  while (a < n) {
    std::size_t b = a + 1;  // segment [a, b)
    while (b < n && (*t)[b] - (*t)[b - 1] <= gap) ++b;
    // Times relative to the segment's first row (s), for the sums' precision.
    std::vector<double> x(b - a);
    for (std::size_t i = a; i < b; ++i) x[i - a] = NsToSeconds((*t)[i] - (*t)[a]);
    const long m = static_cast<long>(b - a);
    for (long i = 0; i < m; ++i) {
      const long lo = std::max(0L, i - half), hi = std::min(m - 1, i + half);
      double sk = 0.0, st = 0.0, skk = 0.0, skt = 0.0;
      const double cnt = static_cast<double>(hi - lo + 1);
      for (long k = lo; k <= hi; ++k) {
        const double kk = static_cast<double>(k - i);
        sk += kk;
        st += x[static_cast<std::size_t>(k)];
        skk += kk * kk;
        skt += kk * x[static_cast<std::size_t>(k)];
      }
      const double den = cnt * skk - sk * sk;
      // The line's value at k = i (its intercept, index measured from i).
      const double v = den > 0.0 ? (st * skk - sk * skt) / den : x[static_cast<std::size_t>(i)];
      out[a + static_cast<std::size_t>(i)] = (*t)[a] + SecondsToNs(v);
      const double d = x[static_cast<std::size_t>(i)] - v;
      sum2 += d * d;
      worst = std::max(worst, std::abs(d));
    }
    a = b;
  }
  for (std::size_t i = 1; i < n; ++i)
    if (out[i] <= out[i - 1])
      throw DataError("imu.stamps regular: the local lines do not increase at row " +
                      std::to_string(i) + " (stamps too irregular for regular_window_s)");
  *t = std::move(out);
  rep->regular_used = true;
  rep->regular_rms_s = std::sqrt(sum2 / static_cast<double>(n));
  rep->regular_max_s = worst;
}

}  // namespace

std::string ImportConfig::Validate() const {
  if (name.empty()) return "name: required";
  if (imu_file.empty() || imu_mapping.empty()) return "imu.file and imu.mapping: required";
  if (imu_tag.empty() && !imu_start_given)
    return "imu: a tag file (imu.tag) or imu.start_gpst is required to put the IMU on GPST";
  if (gnss_file.empty()) return "gnss.file: required";
  if (!std::isfinite(imu_time_offset_s) || std::abs(imu_time_offset_s) > 10.0)
    return "imu.time_offset_s: expected a few seconds at most";
  if (const std::string e = imu_noise.Validate(); !e.empty()) return "imu.noise: " + e;
  if (imu_noise.gyro_noise <= 0.0 || imu_noise.accel_noise <= 0.0)
    return "imu.noise: the gyro and accelerometer white noise must be > 0";
  if (const std::string e = imu_unmodelled.Validate(); !e.empty()) return "imu.unmodelled: " + e;
  if (!(level_s > 0.0) || level_s > 600.0) return "initial.level_s: expected (0, 600] s";
  if (!(course_distance_m >= 0.5) || course_distance_m > 100.0)
    return "initial.course_distance_m: expected [0.5, 100] m";
  if (!(gnss_latency_s >= 0.0) || gnss_latency_s > 1.0) return "gnss.latency_s: expected [0, 1] s";
  if (gnss_velocity_latency_s &&
      (!(*gnss_velocity_latency_s >= 0.0) || *gnss_velocity_latency_s > 1.0))
    return "gnss.velocity_latency_s: expected [0, 1] s, or auto";
  if ((initial_sigma.pos.array() <= 0.0).any() || (initial_sigma.vel.array() <= 0.0).any() ||
      (initial_sigma.att.array() <= 0.0).any())
    return "initial sigmas must be > 0";
  return {};
}

std::string ImportConfig::ImuPath() const {
  return Resolve(Resolve(fs::path(source).parent_path().string(), log_dir), imu_file);
}
std::string ImportConfig::MappingPath() const {
  return Resolve(fs::path(source).parent_path().string(), imu_mapping);
}
std::string ImportConfig::TagPath() const {
  return imu_tag.empty()
             ? std::string()
             : Resolve(Resolve(fs::path(source).parent_path().string(), log_dir), imu_tag);
}
std::string ImportConfig::GnssPath() const {
  return Resolve(Resolve(fs::path(source).parent_path().string(), log_dir), gnss_file);
}

ImportConfig ReadImportConfig(const std::string& path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw DataError(path + ": cannot open the import config");
  } catch (const YAML::Exception& e) {
    throw DataError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const Reader r(path);
  r.Keys(y, "import",
         {"name", "description", "platform", "log_dir", "imu", "mounting", "gnss", "initial"});
  ImportConfig c;
  c.source = path;
  c.name = r.String(y, "name", "import");
  if (y["platform"]) {
    const std::optional<Platform> p = PlatformFromName(r.String(y, "platform", "import"));
    if (!p) r.Fail(y["platform"], "platform: expected vessel, land or unknown");
    c.platform = *p;
  }
  c.description = r.String(y, "description", "import", false);
  c.log_dir = r.String(y, "log_dir", "import", false);

  const YAML::Node im = r.Get(y, "imu", "import");
  r.Keys(im, "imu",
         {"file", "mapping", "tag", "timing", "stamps", "regular_window_s", "start_gpst",
          "time_offset_s", "noise", "unmodelled"});
  c.imu_file = r.String(im, "file", "imu");
  c.imu_mapping = r.String(im, "mapping", "imu");
  c.imu_tag = r.String(im, "tag", "imu", false);
  if (im["start_gpst"]) {
    if (!ParseGpstText(r.String(im, "start_gpst", "imu"), &c.imu_start_gpst))
      r.Fail(im["start_gpst"], "imu.start_gpst: expected \"YYYY-MM-DD hh:mm:ss.sss\" (GPST)");
    c.imu_start_given = true;
    if (!c.imu_tag.empty())
      r.Fail(im["start_gpst"], "imu: give either a tag file or start_gpst, not both");
  }
  c.imu_time_offset_s = r.Number(im, "time_offset_s", "imu", 0.0);
  if (im["timing"]) {
    const std::string t = r.String(im, "timing", "imu");
    if (t == "arrival")
      c.arrival_timing = true;
    else if (t != "tick")
      r.Fail(im["timing"], "imu.timing: expected tick or arrival, got '" + t + "'");
    if (c.arrival_timing && c.imu_tag.empty())
      r.Fail(im["timing"], "imu.timing: arrival needs a tag file (imu.tag)");
  }
  if (im["stamps"]) {
    const std::string st = r.String(im, "stamps", "imu");
    if (st == "regular")
      c.regular_stamps = true;
    else if (st != "logged")
      r.Fail(im["stamps"], "imu.stamps: expected logged or regular, got '" + st + "'");
  }
  c.regular_window_s = r.Number(im, "regular_window_s", "imu", c.regular_window_s);
  if (!(c.regular_window_s > 0.0) || c.regular_window_s > 60.0)
    r.Fail(im["regular_window_s"], "imu.regular_window_s: expected (0, 60] s");
  const YAML::Node n = r.Get(im, "noise", "imu");
  r.Keys(n, "imu.noise", internal::WithImuNoiseKeys({}));
  c.imu_noise = internal::ReadImuNoise(r, n, "imu.noise");
  if (const YAML::Node u = im["unmodelled"])
    c.imu_unmodelled = internal::ReadImuUnmodelled(r, u, "imu.unmodelled");

  if (const YAML::Node m = y["mounting"]) {
    r.Keys(m, "mounting", {"sensor_to_body_deg", "imu_m", "antenna_m"});
    if (const YAML::Node rot = m["sensor_to_body_deg"]) {
      if (!rot.IsSequence() || rot.size() == 0)
        r.Fail(rot, "mounting.sensor_to_body_deg: expected a list of [roll, pitch, yaw] (deg)");
      for (std::size_t i = 0; i < rot.size(); ++i) {
        const YAML::Node e = rot[i];
        if (!e.IsSequence() || e.size() != 3)
          r.Fail(e, "mounting.sensor_to_body_deg: expected [roll, pitch, yaw] (deg)");
        Eigen::Vector3d rpy;
        for (std::size_t k = 0; k < 3; ++k)
          rpy(static_cast<int>(k)) = r.ToNumber(e[k], "mounting.sensor_to_body_deg");
        c.rotations_deg.push_back(rpy);
        c.C_bs = so3::MatrixFromEuler(rpy.z() * kDeg, rpy.y() * kDeg, rpy.x() * kDeg) * c.C_bs;
      }
    }
    c.imu_position_m = r.Vec3(m, "imu_m", "mounting", Eigen::Vector3d::Zero());
    c.antenna_position_m = r.Vec3(m, "antenna_m", "mounting", Eigen::Vector3d::Zero());
  }

  const YAML::Node g = r.Get(y, "gnss", "import");
  r.Keys(g, "gnss",
         {"file", "quality", "sigma_floor_pos_m", "sigma_floor_vel_m_s", "sigma_by_quality",
          "velocity", "latency_s", "velocity_latency_s", "nominal_sigma_pos_m",
          "nominal_sigma_vel_m_s"});
  c.gnss_file = r.String(g, "file", "gnss");
  if (const YAML::Node q = g["quality"]) {
    if (!q.IsSequence()) r.Fail(q, "gnss.quality: expected a list of RTKLIB Q flags (1..6)");
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double v = r.ToNumber(q[i], "gnss.quality");
      if (v != std::floor(v) || v < 1 || v > 6)
        r.Fail(q[i], "gnss.quality: expected RTKLIB Q flags 1 (fix) .. 6 (PPP)");
      c.pos.quality.insert(static_cast<int>(v));
    }
  }
  c.pos.sigma_floor_pos_m = r.Number(g, "sigma_floor_pos_m", "gnss", 0.0);
  c.pos.sigma_floor_vel_m_s = r.Number(g, "sigma_floor_vel_m_s", "gnss", 0.0);
  if (const YAML::Node q = g["sigma_by_quality"]) {
    if (!q.IsMap())
      r.Fail(q,
             "gnss.sigma_by_quality: expected a mapping from RTKLIB Q flags (1..6) to "
             "{scale, floor_pos_m, floor_vel_m_s}");
    for (const auto& kv : q) {
      const double flag = r.ToNumber(kv.first, "gnss.sigma_by_quality");
      if (flag != std::floor(flag) || flag < 1 || flag > 6)
        r.Fail(kv.first, "gnss.sigma_by_quality: expected RTKLIB Q flags 1 (fix) .. 6 (PPP)");
      const std::string w = "gnss.sigma_by_quality." + kv.first.Scalar();
      r.Keys(kv.second, w, {"scale", "floor_pos_m", "floor_vel_m_s"});
      PosOptions::QualitySigma qs;
      qs.scale = r.Number(kv.second, "scale", w, 1.0);
      qs.floor_pos_m = r.Number(kv.second, "floor_pos_m", w, 0.0);
      qs.floor_vel_m_s = r.Number(kv.second, "floor_vel_m_s", w, 0.0);
      if (!(qs.scale > 0.0) || !std::isfinite(qs.scale))
        r.Fail(kv.second, w + ".scale: expected a number > 0");
      if (!(qs.floor_pos_m >= 0.0) || !(qs.floor_vel_m_s >= 0.0) ||
          !std::isfinite(qs.floor_pos_m) || !std::isfinite(qs.floor_vel_m_s))
        r.Fail(kv.second, w + ": floors must be >= 0 (m, m/s)");
      c.pos.sigma_by_quality[static_cast<int>(flag)] = qs;
    }
  }
  c.gnss_velocity = r.Bool(g, "velocity", "gnss", true);
  c.gnss_latency_s = r.Number(g, "latency_s", "gnss", 0.0);
  if (const YAML::Node vl = g["velocity_latency_s"]) {
    if (vl.IsScalar() && vl.Scalar() == "auto")
      c.gnss_velocity_latency_auto = true;
    else
      c.gnss_velocity_latency_s = r.ToNumber(vl, "gnss.velocity_latency_s (s, or auto)");
  }
  c.nominal_sigma_pos_m = r.Vec3(g, "nominal_sigma_pos_m", "gnss", Eigen::Vector3d::Zero());
  c.nominal_sigma_vel_m_s = r.Vec3(g, "nominal_sigma_vel_m_s", "gnss", Eigen::Vector3d::Zero());

  if (const YAML::Node in = y["initial"]) {
    r.Keys(in, "initial",
           {"yaw_deg", "course_distance_m", "level_s", "sigma_pos_m", "sigma_vel_m_s",
            "sigma_att_deg", "sigma_gyro_bias_rad_s", "sigma_accel_bias_m_s2"});
    const YAML::Node yaw = in["yaw_deg"];
    if (yaw && yaw.IsScalar() && yaw.Scalar() == "first_course")
      c.initial_yaw_first_course = true;
    else
      c.initial_yaw_deg = r.Number(in, "yaw_deg", "initial", 0.0);
    c.course_distance_m = r.Number(in, "course_distance_m", "initial", c.course_distance_m);
    c.level_s = r.Number(in, "level_s", "initial", 1.0);
    c.initial_sigma.pos = r.Vec3(in, "sigma_pos_m", "initial", c.initial_sigma.pos);
    c.initial_sigma.vel = r.Vec3(in, "sigma_vel_m_s", "initial", c.initial_sigma.vel);
    c.initial_sigma.att = r.Vec3(in, "sigma_att_deg", "initial", c.initial_sigma.att / kDeg) * kDeg;
    c.initial_sigma_b_g = r.Vec3(in, "sigma_gyro_bias_rad_s", "initial", Eigen::Vector3d::Zero());
    c.initial_sigma_b_a = r.Vec3(in, "sigma_accel_bias_m_s2", "initial", Eigen::Vector3d::Zero());
  }
  if (const std::string e = c.Validate(); !e.empty()) r.Fail(y, e);
  return c;
}

std::string FindImportConfig(const std::string& name_or_path,
                             const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / name_or_path / "import.yaml";
    if (fs::is_regular_file(p)) return p.string();
  }
  return {};
}

std::vector<std::string> ListImportConfigs(const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  std::vector<std::string> v;
  for (const std::string& d : dirs) {
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d))
      if (fs::is_regular_file(e.path() / "import.yaml")) v.push_back(e.path().filename().string());
    if (!v.empty()) break;
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::vector<std::string> MissingLogFiles(const ImportConfig& c) {
  namespace fs = std::filesystem;
  std::vector<std::string> v;
  if (!fs::is_regular_file(c.ImuPath())) v.push_back("IMU log: " + c.ImuPath());
  if (!c.TagPath().empty() && !fs::is_regular_file(c.TagPath()))
    v.push_back("tag file: " + c.TagPath());
  if (!fs::is_regular_file(c.GnssPath())) v.push_back("GNSS solutions: " + c.GnssPath());
  return v;
}

std::string FormatGpst(GpstNs t) {
  const GpstNs day = 86400LL * kNsPerSecond;
  const GpstNs week = 7 * day;
  const std::int64_t w = t / week;
  const double sow = static_cast<double>(t - w * week) * 1e-9;
  // Calendar date: days from 1980-01-06 (a Sunday), civil-from-days (H. Hinnant, 2013).
  std::int64_t z = t / day + 3657 + 719468;  // days since 0000-03-01
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const int dd = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int mm = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  const int yy = static_cast<int>(yoe + era * 400 + (mm <= 2));
  const double sod = static_cast<double>(t % day) * 1e-9;
  const int hh = static_cast<int>(sod / 3600);
  const int mi = static_cast<int>((sod - hh * 3600) / 60);
  const double ss = sod - hh * 3600 - mi * 60;
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d %02d:%02d:%06.3f GPST (week %lld, SOW %.3f s)", yy,
                mm, dd, hh, mi, ss, static_cast<long long>(w), sow);
  return buf;
}

std::vector<std::string> ImportReport::Lines() const {
  std::vector<std::string> out = ImuCsvReportLines(imu);
  if (arrival_used) {
    std::ostringstream a;
    a.precision(4);
    a << "arrival timing: rows received " << arrival_median_s * 1e3
      << " ms (median) after their tick time from the tag's start, " << arrival_min_s * 1e3
      << " .. " << arrival_max_s * 1e3 << " ms; tag offsets "
      << (arrival_crlf_added ? "count \\r\\n line ends (one byte per line more than the file)"
                             : "match the file's bytes");
    out.push_back(a.str());
  }
  if (regular_used) {
    std::ostringstream a;
    a.precision(3);
    a << "regular stamps: the logged stamps lie " << regular_rms_s * 1e3 << " ms (RMS), at most "
      << regular_max_s * 1e3 << " ms, from the local lines they were replaced by";
    out.push_back(a.str());
  }
  out.push_back("data set t = 0 at " + FormatGpst(epoch_gpst));
  std::ostringstream o;
  o << "GNSS epochs: " << gnss_read << " read, " << gnss_kept << " kept; by quality flag:";
  for (const auto& [q, k] : gnss_quality_counts) o << " Q" << q << ":" << k;
  out.push_back(o.str());
  o.str("");
  o << "  dropped: " << gnss_quality_dropped << " by the quality filter, " << gnss_before_imu
    << " before the first IMU row, " << gnss_after_imu << " after the last";
  out.push_back(o.str());
  o.str("");
  o << "  raised to the sigma floor: " << gnss_floored_pos << " positions, " << gnss_floored_vel
    << " velocities; median step " << gnss_median_step_s << " s";
  out.push_back(o.str());
  o.str("");
  o << "  the kept epochs span " << gnss_first_s << " .. " << gnss_last_s << " s";
  out.push_back(o.str());
  o.str("");
  if (velocity_latency_auto) {
    out.push_back("  velocity latency (auto, from the .pos's positions and velocities): " +
                  velocity_latency.Describe() +
                  (velocity_latency.found ? "" : "; the positions' latency kept"));
  }
  if (velocity_latency_applied_s != 0.0) {
    o << "  velocities taken " << velocity_latency_applied_s
      << " s before their stamps (their time of validity)";
    out.push_back(o.str());
    o.str("");
  }
  o.precision(4);
  o << "levelling: mean specific force in b (" << level_f_b.x() << ", " << level_f_b.y() << ", "
    << level_f_b.z() << ") m/s^2, |f| - g = " << level_f_b.norm() - level_gravity_m_s2
    << " m/s^2 (upright and level at rest: about (0, 0, -g))";
  out.push_back(o.str());
  if (first_course.used) {
    o.str("");
    o << "initial yaw: " << first_course.yaw_deg << " deg, the course of the first metres from "
      << first_course.set_off_s << " s to " << first_course.t_s << " s (" << first_course.course_deg
      << " deg), set off " << (first_course.backwards ? "backwards" : "forwards")
      << " (the IMU's forward velocity " << first_course.imu_forward_m_s << " m/s, the mean speed "
      << first_course.mean_speed_m_s << " m/s"
      << (first_course.direction_known ? "" : ": too little to tell, forwards assumed") << ")";
    out.push_back(o.str());
  }
  return out;
}

// `initial.yaw_deg: first_course` (ImportConfig): the course of the antenna's first
// course_distance_m from its position at t = 0 (f0), and whether the platform set off forwards:
// the forward velocity the IMU gained from the set-off (the last fix within 0.2 m of the start)
// to that fix, from the forward specific force less its mean at rest (which holds the bias and
// the gravity of the levelled tilt). Throws DataError if the antenna never moves that far.
static ImportReport::FirstCourse FirstCourse(const Dataset& d, const GnssFix& f0,
                                             const Eigen::Vector3d& f_rest, const ImportConfig& c) {
  const earth::RadiiT<double> rad = earth::Radii(f0.pos.lat);
  auto ne = [&](const GnssFix& f) {
    return Eigen::Vector2d(
        (f.pos.lat - f0.pos.lat) * (rad.meridian + f0.pos.h),
        (f.pos.lon - f0.pos.lon) * (rad.prime_vertical + f0.pos.h) * std::cos(f0.pos.lat));
  };
  ImportReport::FirstCourse out;
  out.used = true;
  TimeNs set_off = d.gnss.front().t;
  Eigen::Vector2d x_set_off = ne(d.gnss.front());
  for (const GnssFix& f : d.gnss) {
    if (f.t < 0) continue;
    const Eigen::Vector2d x = ne(f);
    if (x.norm() < 0.2) set_off = f.t, x_set_off = x;
    if (x.norm() < c.course_distance_m) continue;
    out.course_deg = std::atan2(x.y(), x.x()) / kDeg;
    out.t_s = NsToSeconds(f.t);
    out.set_off_s = NsToSeconds(set_off);
    double v = 0.0;
    for (std::size_t i = 1; i < d.imu.size(); ++i) {
      if (d.imu[i].t <= set_off) continue;
      if (d.imu[i].t > f.t) break;
      v += (d.imu[i].f_b.x() - f_rest.x()) * NsToSeconds(d.imu[i].t - d.imu[i - 1].t);
    }
    out.imu_forward_m_s = v;
    // Setting off from rest, the IMU gains the speed reached, about twice the mean speed since
    // the set-off. A gain below 0.3 of the mean speed tells nothing (the platform was already
    // moving, or the IMU's noise wins): forwards is assumed, and said.
    const double dt = NsToSeconds(f.t - set_off);
    out.mean_speed_m_s = dt > 0.0 ? (x - x_set_off).norm() / dt : 0.0;
    out.direction_known = out.mean_speed_m_s > 0.0 && std::abs(v) >= 0.3 * out.mean_speed_m_s;
    out.backwards = out.direction_known && v < 0.0;
    out.yaw_deg = out.course_deg + (out.backwards ? 180.0 : 0.0);
    if (out.yaw_deg > 180.0) out.yaw_deg -= 360.0;
    return out;
  }
  throw DataError(c.source + ": initial.yaw_deg: first_course: the antenna never moves " +
                  std::to_string(c.course_distance_m) + " m from where it is at t = 0");
}

Dataset ImportLog(const ImportConfig& c, ImportReport* report) {
  if (const std::string e = c.Validate(); !e.empty()) throw DataError(c.source + ": " + e);
  ImportReport rep;
  const ImuCsvMapping mapping = ReadImuMapping(c.MappingPath());
  ImuCsv imu = ReadImuCsv(c.ImuPath(), mapping);
  rep.imu = imu.report;
  if (imu.rows.size() < 2) throw DataError(c.ImuPath() + ": fewer than 2 IMU rows");

  // GPST of every row (ns), the offset applied. Times far outside a log's span (a counter in
  // the wrong unit) are refused before they can overflow ns.
  const GpstNs offset = SecondsToNs(c.imu_time_offset_s);
  for (const ImuCsvRow& row : imu.rows) {
    const double rel = row.time_s - imu.rows.front().time_s;
    const bool absolute = mapping.time_base != ImuCsvMapping::TimeBase::kTick;
    if (!(rel < 1e7) || (absolute && !(row.time_s >= 0.0 && row.time_s < 1e10)))
      throw DataError(c.ImuPath() + ":" + std::to_string(row.line) + ": time " +
                      std::to_string(row.time_s) + " s lies " +
                      (absolute ? "outside [0, 1e10) s or " : "") +
                      "over 1e7 s after the first row's (is the mapping's time unit right?)");
  }
  std::vector<GpstNs> gpst(imu.rows.size());
  switch (mapping.time_base) {
    case ImuCsvMapping::TimeBase::kTick: {
      if (c.imu_tag.empty()) {
        for (std::size_t i = 0; i < imu.rows.size(); ++i)
          gpst[i] =
              c.imu_start_gpst + SecondsToNs(imu.rows[i].time_s - imu.rows[0].time_s) + offset;
        break;
      }
      const TimeTagFile tag = ReadRtklibTag(c.TagPath());
      GpstNs shift = 0;
      if (c.arrival_timing) {
        // The tag's byte offsets count the stream as logged; a file whose "\r\n" line ends
        // were turned into "\n" is one byte per line shorter. Which it is: the rule under which
        // the last row's end is the tag file's last offset (nothing else fits a whole log).
        const ImuCsvRow& last = imu.rows.back();
        const std::uint64_t last_tag = tag.tags.empty() ? 0 : tag.tags.back().offset;
        bool add_line = false;
        if (last.end_byte + (last.crlf ? 0 : last.line) == last_tag)
          add_line = !last.crlf;
        else if (last.end_byte != last_tag)
          throw DataError(c.TagPath() + ": its last byte offset (" + std::to_string(last_tag) +
                          ") is neither the IMU log's end (" + std::to_string(last.end_byte) +
                          " bytes) nor that with \\r\\n line ends; arrival timing cannot "
                          "place the rows (use timing: tick)");
        std::vector<double> d;
        d.reserve(imu.rows.size());
        for (const ImuCsvRow& row : imu.rows) {
          const std::uint64_t o = row.end_byte + (add_line ? row.line : 0);
          const GpstNs tick_time = tag.start + SecondsToNs(row.time_s - imu.rows[0].time_s);
          d.push_back(NsToSeconds(tag.GpstAtOffset(o) - tick_time));
        }
        rep.arrival_used = true;
        rep.arrival_crlf_added = add_line;
        rep.arrival_min_s = *std::min_element(d.begin(), d.end());
        rep.arrival_max_s = *std::max_element(d.begin(), d.end());
        rep.arrival_median_s = Median(d);
        shift = SecondsToNs(rep.arrival_median_s);
      }
      for (std::size_t i = 0; i < imu.rows.size(); ++i)
        gpst[i] = tag.start + shift + SecondsToNs(imu.rows[i].time_s - imu.rows[0].time_s) + offset;
      break;
    }
    case ImuCsvMapping::TimeBase::kGpstSeconds:
      for (std::size_t i = 0; i < imu.rows.size(); ++i)
        gpst[i] = SecondsToNs(imu.rows[i].time_s) + offset;
      break;
    case ImuCsvMapping::TimeBase::kGpsSecondsOfWeek:
      if (mapping.gps_week < 0)
        throw DataError(mapping.source + ": time.base gps_sow needs time.week");
      for (std::size_t i = 0; i < imu.rows.size(); ++i)
        gpst[i] = GpstFromWeekSeconds(mapping.gps_week, imu.rows[i].time_s) + offset;
      break;
  }
  if (c.regular_stamps) RegularizeStamps(c.regular_window_s, rep.imu.median_step_s, &gpst, &rep);
  const GpstNs epoch = gpst.front();
  rep.epoch_gpst = epoch;

  Dataset d;
  DatasetInfo& info = d.info;
  info.name = c.name;
  info.description = c.description;
  info.model = "real";
  info.platform = c.platform;
  info.imu_noise = c.imu_noise;
  info.imu_unmodelled = c.imu_unmodelled;
  info.imu_rate_hz = 1.0 / rep.imu.median_step_s;
  d.imu.reserve(imu.rows.size() - 1);
  for (std::size_t i = 1; i < imu.rows.size(); ++i) {
    ImuSample s;
    s.t = gpst[i] - epoch;
    s.w_b = c.C_bs * imu.rows[i].w_s;
    s.f_b = c.C_bs * imu.rows[i].f_s;
    d.imu.push_back(s);
  }

  const PosFile pos = ReadRtklibPos(c.GnssPath(), c.pos);
  rep.gnss_read = 0;
  for (const auto& [q, k] : pos.quality_counts) {
    rep.gnss_quality_counts.emplace_back(q, k);
    rep.gnss_read += k;
  }
  rep.gnss_quality_dropped = pos.dropped_quality;
  rep.gnss_floored_pos = pos.floored_pos;
  rep.gnss_floored_vel = pos.floored_vel;
  if (pos.epochs.empty()) throw DataError(c.GnssPath() + ": no GNSS epoch kept");
  const bool velocity = pos.has_velocity && c.gnss_velocity;
  rep.gnss_first_s = NsToSeconds(pos.epochs.front().gpst - epoch);
  rep.gnss_last_s = NsToSeconds(pos.epochs.back().gpst - epoch);
  const TimeNs t_last = d.imu.back().t;
  std::vector<double> steps, sn, se, sd, svn, sve, svd;
  for (const PosEpoch& e : pos.epochs) {
    const TimeNs t = e.gpst - epoch;
    if (t <= 0) {
      ++rep.gnss_before_imu;
      continue;
    }
    if (t > t_last) {
      ++rep.gnss_after_imu;
      continue;
    }
    GnssFix f = e.fix;
    f.t = t;
    f.quality = e.quality;
    if (!velocity) {
      f.has_velocity = false;
      f.v_n.setZero();
      f.sigma_vel.setZero();
      f.corr_vel.setZero();
    }
    if (!d.gnss.empty()) steps.push_back(NsToSeconds(t - d.gnss.back().t));
    sn.push_back(f.sigma_pos.x());
    se.push_back(f.sigma_pos.y());
    sd.push_back(f.sigma_pos.z());
    svn.push_back(f.sigma_vel.x());
    sve.push_back(f.sigma_vel.y());
    svd.push_back(f.sigma_vel.z());
    d.gnss.push_back(f);
  }
  rep.gnss_kept = d.gnss.size();
  if (d.gnss.size() < 2)
    throw DataError(c.GnssPath() + ": fewer than 2 GNSS epochs within the IMU log's span");
  rep.gnss_median_step_s = Median(steps);

  GnssSetup& gs = info.gnss;
  gs.rate_hz = 1.0 / rep.gnss_median_step_s;
  const double period = rep.gnss_median_step_s;
  gs.time_offset = std::fmod(NsToSeconds(d.gnss.front().t), period);
  if (!(gs.time_offset < period)) gs.time_offset = 0.0;
  gs.lever_arm_b = c.antenna_position_m - c.imu_position_m;
  gs.velocity = velocity;
  gs.correlations = true;
  gs.quality = true;
  gs.latency = c.gnss_latency_s;
  if (c.gnss_velocity_latency_s) gs.velocity_latency = *c.gnss_velocity_latency_s;
  if (c.gnss_velocity_latency_auto && velocity) {
    rep.velocity_latency_auto = true;
    rep.velocity_latency = EstimateVelocityLatency(d.gnss);
    gs.velocity_latency = c.gnss_latency_s + rep.velocity_latency.latency_s;  // 0 if not found
  }
  rep.velocity_latency_applied_s = gs.VelocityLatency();
  gs.sigma_pos = c.nominal_sigma_pos_m.isZero()
                     ? Eigen::Vector3d(Median(sn), Median(se), Median(sd))
                     : c.nominal_sigma_pos_m;
  if (velocity)
    gs.sigma_vel = c.nominal_sigma_vel_m_s.isZero()
                       ? Eigen::Vector3d(Median(svn), Median(sve), Median(svd))
                       : c.nominal_sigma_vel_m_s;
  if (const std::string e = gs.Validate(); !e.empty()) throw DataError(c.source + ": gnss: " + e);

  // The initial estimate at t = 0.
  InitialEstimate& ini = info.initial;
  ini.t = 0;
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
  int nf = 0;
  for (const ImuSample& s : d.imu) {
    if (NsToSeconds(s.t) > c.level_s) break;
    f_mean += s.f_b;
    ++nf;
  }
  if (nf == 0) f_mean = d.imu.front().f_b, nf = 1;
  f_mean /= nf;
  const GnssFix f0 = FixAt(pos.epochs, epoch);
  rep.level_f_b = f_mean;
  rep.level_gravity_m_s2 = earth::NormalGravityNed(f0.pos.lat, f0.pos.h).z();
  // f_b = -g (-sin(pitch), sin(roll) cos(pitch), cos(roll) cos(pitch)) for gravity down
  // (Groves 2013, Eq. 5.101-5.102: levelling).
  const double roll = std::atan2(-f_mean.y(), -f_mean.z());
  const double pitch = std::atan2(f_mean.x(), std::hypot(f_mean.y(), f_mean.z()));
  double yaw_deg = c.initial_yaw_deg;
  if (c.initial_yaw_first_course) {
    rep.first_course = FirstCourse(d, f0, f_mean, c);
    yaw_deg = rep.first_course.yaw_deg;
  }
  ini.q_nb = so3::QuatFromEuler(yaw_deg * kDeg, pitch, roll);
  // The IMU's position: the antenna's less the lever arm, turned into n.
  const Eigen::Vector3d d_n = ini.q_nb * gs.lever_arm_b;
  const earth::RadiiT<double> rad = earth::Radii(f0.pos.lat);
  ini.pos = f0.pos;
  ini.pos.lat -= d_n.x() / (rad.meridian + f0.pos.h);
  ini.pos.lon -= d_n.y() / ((rad.prime_vertical + f0.pos.h) * std::cos(f0.pos.lat));
  ini.pos.h += d_n.z();
  ini.v_n = f0.has_velocity ? f0.v_n : Eigen::Vector3d::Zero();
  ini.sigma = c.initial_sigma;
  ini.sigma_b_g = c.initial_sigma_b_g.isZero()
                      ? Eigen::Vector3d::Constant(c.imu_noise.gyro_bias_sigma)
                      : c.initial_sigma_b_g;
  ini.sigma_b_a = c.initial_sigma_b_a.isZero()
                      ? Eigen::Vector3d::Constant(c.imu_noise.accel_bias_sigma)
                      : c.initial_sigma_b_a;

  // The record.
  YAML::Emitter em;
  em << YAML::BeginMap;
  em << YAML::Key << "config" << YAML::Value << c.source;
  em << YAML::Key << "imu_file" << YAML::Value << c.ImuPath();
  em << YAML::Key << "imu_mapping" << YAML::Value << c.MappingPath();
  if (!c.imu_tag.empty()) em << YAML::Key << "imu_tag" << YAML::Value << c.TagPath();
  em << YAML::Key << "gnss_file" << YAML::Value << c.GnssPath();
  em << YAML::Key << "epoch_gpst" << YAML::Value << FormatGpst(epoch);
  em << YAML::Key << "epoch_gpst_ns" << YAML::Value << std::to_string(epoch);
  em << YAML::Key << "imu_time_offset_s" << YAML::Value << FormatDouble(c.imu_time_offset_s);
  em << YAML::Key << "sensor_to_body_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const Eigen::Vector3d& r : c.rotations_deg)
    em << YAML::Flow << YAML::BeginSeq << FormatDouble(r.x()) << FormatDouble(r.y())
       << FormatDouble(r.z()) << YAML::EndSeq;
  em << YAML::EndSeq;
  em << YAML::Key << "imu_m" << YAML::Value << YAML::Flow << YAML::BeginSeq
     << FormatDouble(c.imu_position_m.x()) << FormatDouble(c.imu_position_m.y())
     << FormatDouble(c.imu_position_m.z()) << YAML::EndSeq;
  em << YAML::Key << "antenna_m" << YAML::Value << YAML::Flow << YAML::BeginSeq
     << FormatDouble(c.antenna_position_m.x()) << FormatDouble(c.antenna_position_m.y())
     << FormatDouble(c.antenna_position_m.z()) << YAML::EndSeq;
  em << YAML::Key << "imu_rows_read" << YAML::Value << rep.imu.lines;
  em << YAML::Key << "imu_repeated_dropped" << YAML::Value << rep.imu.repeated;
  em << YAML::Key << "imu_incomplete_line" << YAML::Value << rep.imu.incomplete_line;
  em << YAML::Key << "imu_gaps" << YAML::Value << rep.imu.gaps.size();
  em << YAML::Key << "gnss_read" << YAML::Value << rep.gnss_read;
  em << YAML::Key << "gnss_kept" << YAML::Value << rep.gnss_kept;
  em << YAML::Key << "gnss_quality_dropped" << YAML::Value << rep.gnss_quality_dropped;
  em << YAML::Key << "gnss_outside_imu" << YAML::Value << rep.gnss_before_imu + rep.gnss_after_imu;
  em << YAML::Key << "gnss_first_s" << YAML::Value << FormatDouble(rep.gnss_first_s);
  em << YAML::Key << "gnss_last_s" << YAML::Value << FormatDouble(rep.gnss_last_s);
  if (rep.velocity_latency_auto)
    em << YAML::Key << "gnss_velocity_latency" << YAML::Value
       << ("auto: " + rep.velocity_latency.Describe());
  if (rep.first_course.used) {
    const ImportReport::FirstCourse& fc = rep.first_course;
    em << YAML::Key << "initial_yaw" << YAML::Value
       << ("first_course: " + FormatDouble(fc.yaw_deg) + " deg, the course from " +
           FormatDouble(fc.set_off_s) + " s to " + FormatDouble(fc.t_s) + " s, set off " +
           (fc.backwards ? "backwards" : "forwards") +
           (fc.direction_known ? "" : " (assumed: the IMU could not tell)") +
           " (IMU forward velocity " + FormatDouble(fc.imu_forward_m_s) + " m/s, mean speed " +
           FormatDouble(fc.mean_speed_m_s) + " m/s)");
  }
  em << YAML::EndMap;
  DatasetRecord rec;
  rec.path = "import";
  rec.yaml = em.c_str();
  info.records.push_back(rec);
  if (report) *report = rep;
  return d;
}

}  // namespace seanav::logs
