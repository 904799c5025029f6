#include "seanav/logs/kfgins.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/so3.h"
#include "text_fields.h"

namespace seanav::logs {

namespace {

using internal::Field;
using internal::LineReader;
using internal::Split;

constexpr double kSecondsPerWeek = 604800.0;
constexpr double kDeg = earth::kDegToRad;
constexpr double kMgal = 1e-5;  // m/s^2 (1 Gal = 1 cm/s^2)

std::string Seconds(double s) {
  std::ostringstream o;
  o.precision(9);
  o << s;
  return o.str();
}

std::string LineList(const std::vector<std::size_t>& lines) {
  std::string s;
  const std::size_t shown = std::min<std::size_t>(lines.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) s += (k ? ", " : "") + std::to_string(lines[k]);
  if (lines.size() > shown) s += ", ... (" + std::to_string(lines.size() - shown) + " more)";
  return s;
}

// The numbers of one row, with the time check every reader makes: strictly increasing, or an
// exact repeat dropped when the caller allows it.
class RowReader {
 public:
  RowReader(const std::string& path, const char* what) : path_(path), what_(what), in_(path) {
    if (!in_) throw DataError(path + ": cannot open the " + what);
  }

  // The next non-blank line: its fields and their numbers. False at the end of the file.
  bool Next(const std::vector<const char*>* names_by_count[], std::size_t max_count) {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      fields_ = Split(text);
      if (fields_.empty()) continue;  // a blank line holds nothing
      const LineReader r = Reader();
      const std::size_t n = fields_.size();
      const std::vector<const char*>* names = n <= max_count ? names_by_count[n] : nullptr;
      if (!names) r.Fail(fields_.back(), ExpectedColumns(names_by_count, max_count, n));
      values_.resize(n);
      for (std::size_t k = 0; k < n; ++k) values_[k] = r.Number(fields_[k], (*names)[k]);
      return true;
    }
    return false;
  }

  // True if the row at time t is taken; false if it is an exact repeat of the previous one,
  // dropped (its line added to *repeated). Refuses a time that does not increase otherwise.
  bool Order(GpstNs t, std::size_t time_column, RepeatedRows mode,
             std::vector<std::size_t>* repeated) {
    const LineReader r = Reader();
    const Field& f = fields_[time_column];
    if (have_) {
      if (t == prev_t_) {
        if (mode == RepeatedRows::kDropExact && values_ == prev_values_) {
          repeated->push_back(line_);
          return false;
        }
        r.Fail(f, mode == RepeatedRows::kDropExact
                      ? "the time repeats line " + std::to_string(prev_line_) +
                            "'s with other values (only exact repeats are dropped)"
                      : "the time repeats line " + std::to_string(prev_line_) +
                            "'s (a repeated row; RepeatedRows::kDropExact drops exact repeats)");
      }
      if (t < prev_t_) {
        const double back = NsToSeconds(prev_t_ - t);
        r.Fail(f, "the time goes back by " + Seconds(back) + " s from line " +
                      std::to_string(prev_line_) +
                      (back > kSecondsPerWeek / 2
                           ? " (a GPS week rollover inside a file is not supported)"
                           : ""));
      }
    }
    prev_t_ = t;
    prev_values_ = values_;
    prev_line_ = line_;
    have_ = true;
    return true;
  }

  LineReader Reader() const { return LineReader(path_, line_); }
  const std::vector<Field>& fields() const { return fields_; }
  const std::vector<double>& values() const { return values_; }
  std::size_t line() const { return line_; }

  // Seconds of week in [0, 604800) from column k.
  double SecondsOfWeek(std::size_t k) const {
    const double s = values_[k];
    if (!(s >= 0.0) || !(s < kSecondsPerWeek))
      Reader().Fail(fields_[k], "seconds of week: expected a time in [0, 604800) s, got '" +
                                    fields_[k].text + "'");
    return s;
  }
  void LatLon(std::size_t k) const {
    if (std::abs(values_[k]) > 90.0)
      Reader().Fail(fields_[k], "latitude: expected degrees in [-90, 90]");
    if (std::abs(values_[k + 1]) > 180.0)
      Reader().Fail(fields_[k + 1], "longitude: expected degrees in [-180, 180]");
  }
  Eigen::Vector3d Vec3(std::size_t k) const {
    return Eigen::Vector3d(values_[k], values_[k + 1], values_[k + 2]);
  }
  Eigen::Vector3d Sigmas(std::size_t k, const char* what) const {
    for (std::size_t i = k; i < k + 3; ++i)
      if (!(values_[i] > 0.0)) Reader().Fail(fields_[i], std::string(what) + ": expected > 0");
    return Vec3(k);
  }

 private:
  std::string ExpectedColumns(const std::vector<const char*>* names_by_count[],
                              std::size_t max_count, std::size_t got) const {
    std::string s = "expected ";
    bool first = true;
    for (std::size_t n = 0; n <= max_count; ++n) {
      if (!names_by_count[n]) continue;
      s += first ? "" : " or ";
      s += std::to_string(n) + " columns (";
      for (std::size_t k = 0; k < n; ++k)
        s += (k ? " " : "") + std::string((*names_by_count[n])[k]);
      s += ")";
      first = false;
    }
    return s + " in a " + what_ + ", got " + std::to_string(got);
  }

  const std::string& path_;
  std::string what_;
  std::ifstream in_;
  std::size_t line_ = 0;
  std::vector<Field> fields_;
  std::vector<double> values_, prev_values_;
  GpstNs prev_t_ = 0;
  std::size_t prev_line_ = 0;
  bool have_ = false;
};

void CheckWeek(int gps_week) {
  if (gps_week < 0 || gps_week > 10434)
    throw std::invalid_argument("GPS week " + std::to_string(gps_week) + ": expected 0 .. 10434");
}

template <typename T>
T Median(std::vector<T> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string Sentinel(double v, const char* name) {
  if (v == -1.0 || (v >= 0.0 && v < kSecondsPerWeek)) return {};
  return std::string(name) + ": expected -1 or seconds of week in [0, 604800)";
}

std::string Vec3Finite(const Eigen::Vector3d& v, const char* name) {
  return v.allFinite() ? std::string() : std::string(name) + ": expected finite numbers";
}

std::string Vec3Positive(const Eigen::Vector3d& v, const char* name) {
  return (v.array() > 0.0).all() && v.allFinite() ? std::string()
                                                  : std::string(name) + ": expected 3 sigmas > 0";
}

// The truth interpolated at time t inside its span: linear in position and velocity, slerp in
// attitude (rows 5 ms apart).
KfGinsNavRow NavAt(const std::vector<KfGinsNavRow>& rows, GpstNs t) {
  const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                   [](const KfGinsNavRow& r, GpstNs x) { return r.gpst < x; });
  if (it != rows.end() && it->gpst == t) return *it;
  const KfGinsNavRow& a = *(it - 1);
  const KfGinsNavRow& b = *it;
  const double s = static_cast<double>(t - a.gpst) / static_cast<double>(b.gpst - a.gpst);
  KfGinsNavRow r = a;
  r.gpst = t;
  r.pos.lat = a.pos.lat + s * (b.pos.lat - a.pos.lat);
  r.pos.lon = a.pos.lon + s * (b.pos.lon - a.pos.lon);
  r.pos.h = a.pos.h + s * (b.pos.h - a.pos.h);
  r.v_n = a.v_n + s * (b.v_n - a.v_n);
  r.q_nb = a.q_nb.slerp(s, b.q_nb);
  return r;
}

}  // namespace

std::string KfGinsImuOptions::Validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "imu.rate_hz: expected > 0";
  if (!(max_interval_s > 1.0 / rate_hz) || !std::isfinite(max_interval_s))
    return "imu.max_interval_s: expected more than one nominal interval 1/rate_hz";
  if (!(max_rate_rad_s > 0.0)) return "imu.max_rate_rad_s: expected > 0";
  if (!(max_specific_force_m_s2 > 0.0)) return "imu.max_specific_force_m_s2: expected > 0";
  return {};
}

KfGinsImuFile ReadKfGinsImu(const std::string& path, int gps_week,
                            const KfGinsImuOptions& options) {
  CheckWeek(gps_week);
  if (const std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  static const std::vector<const char*> k7 = {"seconds_of_week", "dtheta_x_rad", "dtheta_y_rad",
                                              "dtheta_z_rad",    "dv_x_m_s",     "dv_y_m_s",
                                              "dv_z_m_s"};
  static const std::vector<const char*> k8 = [] {
    std::vector<const char*> v = k7;
    v.push_back("odometer_m_s");
    return v;
  }();
  const std::vector<const char*>* names[9] = {};
  names[7] = &k7;
  names[8] = &k8;
  const TimeNs nominal = SecondsToNs(1.0 / options.rate_hz);
  const TimeNs max_interval = SecondsToNs(options.max_interval_s);
  KfGinsImuFile out;
  RowReader rr(path, "KF-GINS IMU file");
  GpstNs prev = 0;
  while (rr.Next(names, 8)) {
    const LineReader r = rr.Reader();
    const std::vector<Field>& f = rr.fields();
    if (!out.rows.empty() && (f.size() == 8) != out.has_odometer)
      r.Fail(f.back(), "the number of columns changed (" +
                           std::to_string(out.has_odometer ? 8 : 7) + " on line " +
                           std::to_string(out.rows.front().line) + ")");
    const GpstNs t = GpstFromWeekSeconds(gps_week, rr.SecondsOfWeek(0));
    if (!rr.Order(t, 0, options.repeated, &out.repeated_lines)) continue;
    KfGinsImuRow row;
    row.gpst = t;
    row.line = rr.line();
    row.dtheta_b = rr.Vec3(1);
    row.dv_b = rr.Vec3(4);
    if (f.size() == 8) row.odometer_m_s = rr.values()[7];
    out.has_odometer = f.size() == 8;
    if (out.rows.empty()) {
      row.dt = nominal;
    } else if (t - prev > max_interval) {
      row.dt = nominal;
      row.after_gap = true;
      out.gap_lines.push_back(row.line);
    } else {
      row.dt = t - prev;
    }
    const double dt_s = NsToSeconds(row.dt);
    const double w = row.dtheta_b.norm() / dt_s, a = row.dv_b.norm() / dt_s;
    if (w > options.max_rate_rad_s)
      r.Fail(f[1], "angle increments of " + Seconds(row.dtheta_b.norm()) + " rad over " +
                       Seconds(dt_s) + " s imply " + Seconds(w) + " rad/s, above " +
                       Seconds(options.max_rate_rad_s) +
                       " (degrees instead of radians? rates instead of increments? a time too "
                       "close to the previous row's?)");
    if (a > options.max_specific_force_m_s2)
      r.Fail(f[4], "velocity increments of " + Seconds(row.dv_b.norm()) + " m/s over " +
                       Seconds(dt_s) + " s imply " + Seconds(a) + " m/s^2, above " +
                       Seconds(options.max_specific_force_m_s2) +
                       " (specific forces instead of increments? a time too close to the "
                       "previous row's?)");
    prev = t;
    out.rows.push_back(row);
  }
  return out;
}

KfGinsGnssFile ReadKfGinsGnss(const std::string& path, int gps_week, RepeatedRows repeated) {
  CheckWeek(gps_week);
  static const std::vector<const char*> k7 = {"seconds_of_week", "lat_deg",   "lon_deg",  "h_m",
                                              "sigma_n_m",       "sigma_e_m", "sigma_d_m"};
  static const std::vector<const char*> k13 = {
      "seconds_of_week", "lat_deg",      "lon_deg",     "h_m",       "vn_m_s",
      "ve_m_s",          "vd_m_s",       "sigma_n_m",   "sigma_e_m", "sigma_d_m",
      "sigma_vn_m_s",    "sigma_ve_m_s", "sigma_vd_m_s"};
  const std::vector<const char*>* names[14] = {};
  names[7] = &k7;
  names[13] = &k13;
  KfGinsGnssFile out;
  RowReader rr(path, "KF-GINS GNSS file");
  while (rr.Next(names, 13)) {
    const LineReader r = rr.Reader();
    const std::vector<Field>& f = rr.fields();
    if (!out.rows.empty() && (f.size() == 13) != out.has_velocity)
      r.Fail(f.back(), "the number of columns changed (" +
                           std::to_string(out.has_velocity ? 13 : 7) + " on line " +
                           std::to_string(out.rows.front().line) + ")");
    const GpstNs t = GpstFromWeekSeconds(gps_week, rr.SecondsOfWeek(0));
    rr.LatLon(1);
    const bool vel = f.size() == 13;
    const std::size_t sig = vel ? 7 : 4;
    KfGinsGnssRow row;
    row.gpst = t;
    row.line = rr.line();
    row.fix.pos = {rr.values()[1] * kDeg, rr.values()[2] * kDeg, rr.values()[3]};
    row.fix.sigma_pos = rr.Sigmas(sig, "position sigma");
    if (vel) {
      row.fix.has_velocity = true;
      row.fix.v_n = rr.Vec3(4);
      row.fix.sigma_vel = rr.Sigmas(10, "velocity sigma");
    }
    if (!rr.Order(t, 0, repeated, &out.repeated_lines)) continue;
    out.has_velocity = vel;
    out.rows.push_back(row);
  }
  return out;
}

KfGinsNavFile ReadKfGinsNav(const std::string& path, RepeatedRows repeated) {
  static const std::vector<const char*> k11 = {"gps_week", "seconds_of_week", "lat_deg", "lon_deg",
                                               "h_m",      "vn_m_s",          "ve_m_s",  "vd_m_s",
                                               "roll_deg", "pitch_deg",       "yaw_deg"};
  const std::vector<const char*>* names[12] = {};
  names[11] = &k11;
  KfGinsNavFile out;
  RowReader rr(path, "KF-GINS .nav file");
  while (rr.Next(names, 11)) {
    const LineReader r = rr.Reader();
    const std::vector<Field>& f = rr.fields();
    const std::vector<double>& v = rr.values();
    KfGinsNavRow row;
    row.line = rr.line();
    row.week = r.Integer(f[0], "gps_week");
    // Week 10434 ends in 2179, where int64 ns from 1980 run out (as the .pos reader's limit).
    if (row.week < 0 || row.week > 10434) r.Fail(f[0], "gps_week: expected 0 .. 10434");
    row.gpst = GpstFromWeekSeconds(row.week, rr.SecondsOfWeek(1));
    rr.LatLon(2);
    row.pos = {v[2] * kDeg, v[3] * kDeg, v[4]};
    row.v_n = rr.Vec3(5);
    if (std::abs(v[8]) > 180.0) r.Fail(f[8], "roll: expected degrees in [-180, 180]");
    if (std::abs(v[9]) > 90.0) r.Fail(f[9], "pitch: expected degrees in [-90, 90]");
    if (std::abs(v[10]) > 360.0) r.Fail(f[10], "yaw: expected degrees in [-360, 360]");
    row.roll = v[8] * kDeg;
    row.pitch = v[9] * kDeg;
    row.yaw = v[10] * kDeg;
    row.q_nb = so3::QuatFromEuler(row.yaw, row.pitch, row.roll).normalized();
    if (row.q_nb.w() < 0.0) row.q_nb.coeffs() *= -1.0;
    if (!rr.Order(row.gpst, 1, repeated, &out.repeated_lines)) continue;
    out.rows.push_back(row);
  }
  return out;
}

std::string KfGinsOptions::Validate() const {
  if (name.empty()) return "name: expected a data set name";
  if (imu_grade.empty()) return "imu_grade: expected a name (\"real\" if none)";
  if (gps_week < -1) return "gps_week: expected -1 (from the .nav) or a week >= 0";
  if (std::string e = Sentinel(start_sow_s, "start_sow_s"); !e.empty()) return e;
  if (std::string e = Sentinel(end_sow_s, "end_sow_s"); !e.empty()) return e;
  if (start_sow_s >= 0.0 && end_sow_s >= 0.0 && !(end_sow_s > start_sow_s))
    return "end_sow_s: expected after start_sow_s";
  if (std::string e = imu.Validate(); !e.empty()) return e;
  if (std::string e = Vec3Finite(lever_arm_b_m, "lever_arm_b_m"); !e.empty()) return e;
  using Scalar = std::pair<double, const char*>;
  for (const auto& [v, n] :
       {Scalar{arw_deg_sqrt_h, "arw_deg_sqrt_h"}, Scalar{vrw_m_s_sqrt_h, "vrw_m_s_sqrt_h"},
        Scalar{gyro_bias_std_deg_h, "gyro_bias_std_deg_h"},
        Scalar{accel_bias_std_mgal, "accel_bias_std_mgal"}})
    if (!(v > 0.0) || !std::isfinite(v))
      return std::string(n) + ": expected > 0 (the IMU's noise, KF-GINS [imunoise])";
  if (!(bias_corr_time_h > 0.0) || !std::isfinite(bias_corr_time_h))
    return "bias_corr_time_h: expected > 0";
  if (!(gyro_scale_std_ppm >= 0.0) || !(accel_scale_std_ppm >= 0.0) ||
      !std::isfinite(gyro_scale_std_ppm) || !std::isfinite(accel_scale_std_ppm))
    return "gyro_scale_std_ppm, accel_scale_std_ppm: expected finite and >= 0";
  if (std::string e = Vec3Finite(initial_pos_deg_deg_m, "initial_pos_deg_deg_m"); !e.empty())
    return e;
  if (std::abs(initial_pos_deg_deg_m(0)) > 90.0 || std::abs(initial_pos_deg_deg_m(1)) > 180.0)
    return "initial_pos_deg_deg_m: expected latitude in [-90, 90], longitude in [-180, 180]";
  using Vector = std::pair<const Eigen::Vector3d*, const char*>;
  for (const auto& [v, n] : {Vector{&initial_vel_n_m_s, "initial_vel_n_m_s"},
                             Vector{&initial_rpy_deg, "initial_rpy_deg"},
                             Vector{&initial_gyro_bias_deg_h, "initial_gyro_bias_deg_h"},
                             Vector{&initial_accel_bias_mgal, "initial_accel_bias_mgal"}})
    if (std::string e = Vec3Finite(*v, n); !e.empty()) return e;
  for (const auto& [v, n] : {Vector{&initial_sigma_pos_m, "initial_sigma_pos_m"},
                             Vector{&initial_sigma_vel_m_s, "initial_sigma_vel_m_s"},
                             Vector{&initial_sigma_att_deg, "initial_sigma_att_deg"}})
    if (std::string e = Vec3Positive(*v, n); !e.empty()) return e;
  if (!std::isfinite(initial_sigma_gyro_bias_deg_h) ||
      !std::isfinite(initial_sigma_accel_bias_mgal))
    return "initial_sigma_gyro_bias_deg_h, initial_sigma_accel_bias_mgal: expected finite";
  return {};
}

std::vector<std::string> KfGinsReport::Lines() const {
  std::vector<std::string> l;
  const double sow =
      NsToSeconds(gpst_start - GpstFromWeekSeconds(gps_week, 0.0));  // in the week read
  l.push_back("t = 0 is GPST week " + std::to_string(gps_week) + ", " + Seconds(sow) +
              " s of week (" + std::to_string(gpst_start) + " ns since the GPS epoch)");
  l.push_back("IMU: " + std::to_string(imu_rows_read) + " rows read, " +
              std::to_string(imu_before_start) + " at or before t = 0 and " +
              std::to_string(imu_after_end) + " after the end left out");
  auto listed = [&](const char* what, const std::vector<std::size_t>& v, const char* how) {
    if (!v.empty())
      l.push_back(std::string(what) + ": " + std::to_string(v.size()) + " " + how + " (lines " +
                  LineList(v) + ")");
  };
  listed("IMU", imu_repeated_lines, "repeated rows dropped");
  listed("IMU", imu_gap_lines, "rows after a gap, taken to cover one nominal interval");
  listed("GNSS", gnss_repeated_lines, "repeated rows dropped");
  listed("truth", nav_repeated_lines, "repeated rows dropped");
  if (gnss_outside)
    l.push_back("GNSS: " + std::to_string(gnss_outside) + " fixes outside (0, end] left out");
  if (truth_outside)
    l.push_back("truth: " + std::to_string(truth_outside) + " rows outside [0, end] left out");
  if (odometer_left_out) l.push_back("IMU: the odometer column (OB_GINS) is not used");
  if (gnss_velocity_left_out) l.push_back("GNSS: the velocity columns are not used");
  l.push_back(initial_from_truth ? "initial estimate: the truth at t = 0"
                                 : "initial estimate: the given values");
  return l;
}

Dataset KfGinsToDataset(const KfGinsFiles& files, const KfGinsOptions& o, KfGinsReport* report) {
  if (const std::string e = o.Validate(); !e.empty()) throw std::invalid_argument(e);
  KfGinsReport rep;
  KfGinsNavFile nav;
  if (!files.nav.empty()) nav = ReadKfGinsNav(files.nav, o.repeated_nav);
  rep.nav_repeated_lines = nav.repeated_lines;
  if (o.gps_week >= 0) {
    rep.gps_week = o.gps_week;
  } else if (!nav.rows.empty()) {
    rep.gps_week = nav.rows.front().week;
  } else {
    throw std::invalid_argument(
        "gps_week: -1 takes the week from the .nav's first row, but there is " +
        std::string(files.nav.empty() ? "no .nav" : "no row in " + files.nav) +
        "; give the week of the IMU and GNSS files' seconds of week");
  }

  const KfGinsImuFile imu = ReadKfGinsImu(files.imu, rep.gps_week, o.imu);
  if (imu.rows.size() < 2) throw DataError(files.imu + ": expected at least 2 IMU rows");
  rep.imu_rows_read = imu.rows.size();
  rep.imu_repeated_lines = imu.repeated_lines;
  rep.odometer_left_out = imu.has_odometer;
  const std::string week_text = " (GPS week " + std::to_string(rep.gps_week) + ")";

  // t = 0: the last IMU row at or before the start.
  std::size_t i0 = 0;
  if (o.start_sow_s >= 0.0) {
    const GpstNs s = GpstFromWeekSeconds(rep.gps_week, o.start_sow_s);
    if (s < imu.rows.front().gpst)
      throw DataError(files.imu + ": start_sow_s " + Seconds(o.start_sow_s) +
                      " s is before the first IMU row (line " +
                      std::to_string(imu.rows.front().line) + ")" + week_text);
    while (i0 + 1 < imu.rows.size() && imu.rows[i0 + 1].gpst <= s) ++i0;
  }
  const GpstNs t0 = imu.rows[i0].gpst;
  rep.gpst_start = t0;
  const GpstNs end =
      o.end_sow_s >= 0.0 ? GpstFromWeekSeconds(rep.gps_week, o.end_sow_s) : imu.rows.back().gpst;

  Dataset d;
  DatasetInfo& info = d.info;
  rep.imu_before_start = i0 + 1;
  for (std::size_t k = i0 + 1; k < imu.rows.size(); ++k) {
    const KfGinsImuRow& r = imu.rows[k];
    if (r.gpst > end) {
      rep.imu_after_end = imu.rows.size() - k;
      break;
    }
    const double dt_s = NsToSeconds(r.dt);
    ImuSample s;
    s.t = r.gpst - t0;
    s.w_b = r.dtheta_b / dt_s;
    s.f_b = r.dv_b / dt_s;
    d.imu.push_back(s);
    if (r.after_gap) rep.imu_gap_lines.push_back(r.line);
  }
  if (d.imu.empty())
    throw DataError(files.imu + ": no IMU row after the start and up to end_sow_s" + week_text);
  const TimeNs t_end = d.imu.back().t;

  // GNSS fixes of the antenna inside (0, end].
  const KfGinsGnssFile gnss = ReadKfGinsGnss(files.gnss, rep.gps_week, o.repeated_gnss);
  rep.gnss_repeated_lines = gnss.repeated_lines;
  const bool vel = gnss.has_velocity && o.use_gnss_velocity;
  rep.gnss_velocity_left_out = gnss.has_velocity && !o.use_gnss_velocity;
  for (const KfGinsGnssRow& r : gnss.rows) {
    const TimeNs t = r.gpst - t0;
    if (t <= 0 || t > t_end) {
      ++rep.gnss_outside;
      continue;
    }
    GnssFix f = r.fix;
    f.t = t;
    if (!vel) {
      f.has_velocity = false;
      f.v_n.setZero();
      f.sigma_vel.setZero();
    }
    d.gnss.push_back(f);
  }
  if (d.gnss.empty())
    throw DataError(files.gnss + ": no GNSS fix inside the IMU rows' span" + week_text);
  GnssSetup& g = info.gnss;
  if (d.gnss.size() >= 2) {
    std::vector<TimeNs> dts;
    for (std::size_t k = 1; k < d.gnss.size(); ++k) dts.push_back(d.gnss[k].t - d.gnss[k - 1].t);
    g.rate_hz = 1.0 / NsToSeconds(Median(dts));
  } else {
    g.rate_hz = 1.0;
  }
  const TimeNs period = SecondsToNs(1.0 / g.rate_hz);
  g.time_offset = NsToSeconds(d.gnss.front().t % period);
  if (!(g.time_offset < 1.0 / g.rate_hz)) g.time_offset = 0.0;
  g.lever_arm_b = o.lever_arm_b_m;
  g.velocity = vel;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> sp, sv;
    for (const GnssFix& f : d.gnss) {
      sp.push_back(f.sigma_pos(i));
      sv.push_back(f.sigma_vel(i));
    }
    g.sigma_pos(i) = Median(sp);
    g.sigma_vel(i) = vel ? Median(sv) : 0.0;
  }

  // The truth of the IMU inside [0, end], with the antenna at the lever arm.
  const EarthModel earth;  // WGS-84
  if (!nav.rows.empty()) {
    if (nav.rows.back().gpst < t0 || nav.rows.front().gpst - t0 > t_end)
      throw DataError(files.nav + ": the truth (GPS week " + std::to_string(nav.rows.front().week) +
                      " on line " + std::to_string(nav.rows.front().line) +
                      ") does not overlap the IMU rows, read in GPS week " +
                      std::to_string(rep.gps_week));
    for (const KfGinsNavRow& r : nav.rows) {
      const TimeNs t = r.gpst - t0;
      if (t < 0 || t > t_end) {
        ++rep.truth_outside;
        continue;
      }
      TruthRecord x;
      x.t = t;
      x.pos = r.pos;
      x.v_n = r.v_n;
      x.q_nb = r.q_nb;
      const Eigen::Vector3d p = earth.FromGeodetic(r.pos);
      x.antenna = earth.ToGeodetic(earth.Displace(p, r.q_nb * o.lever_arm_b_m));
      d.truth.push_back(x);
    }
    if (d.truth.size() >= 2) {
      std::vector<TimeNs> dts;
      for (std::size_t k = 1; k < d.truth.size(); ++k)
        dts.push_back(d.truth[k].t - d.truth[k - 1].t);
      info.truth_rate_hz = 1.0 / NsToSeconds(Median(dts));
    } else if (!d.truth.empty()) {
      info.truth_rate_hz = g.rate_hz;
    }
  }

  // The initial estimate at t = 0.
  InitialEstimate& e = info.initial;
  e.t = 0;
  rep.initial_from_truth = o.initial_from_truth && !nav.rows.empty();
  if (rep.initial_from_truth) {
    if (t0 < nav.rows.front().gpst || t0 > nav.rows.back().gpst)
      throw DataError(files.nav + ": the truth does not span the start (initial_from_truth)");
    const KfGinsNavRow x = NavAt(nav.rows, t0);
    e.pos = x.pos;
    e.v_n = x.v_n;
    e.q_nb = x.q_nb;
  } else {
    e.pos = {o.initial_pos_deg_deg_m(0) * kDeg, o.initial_pos_deg_deg_m(1) * kDeg,
             o.initial_pos_deg_deg_m(2)};
    e.v_n = o.initial_vel_n_m_s;
    const Eigen::Vector3d a = o.initial_rpy_deg * kDeg;
    e.q_nb = so3::QuatFromEuler(a(2), a(1), a(0)).normalized();
  }
  e.b_g = o.initial_gyro_bias_deg_h * (kDeg / 3600.0);
  e.b_a = o.initial_accel_bias_mgal * kMgal;
  e.sigma.pos = o.initial_sigma_pos_m;
  e.sigma.vel = o.initial_sigma_vel_m_s;
  e.sigma.att = o.initial_sigma_att_deg * kDeg;

  // KF-GINS's noise in SI units (1 h = 3600 s, sqrt(h) = 60 sqrt(s)).
  ImuNoiseParams& n = info.imu_noise;
  n.gyro_noise = o.arw_deg_sqrt_h * kDeg / 60.0;
  n.accel_noise = o.vrw_m_s_sqrt_h / 60.0;
  n.gyro_bias_sigma = o.gyro_bias_std_deg_h * kDeg / 3600.0;
  n.accel_bias_sigma = o.accel_bias_std_mgal * kMgal;
  const double tau_s = o.bias_corr_time_h * 3600.0;
  n.gyro_bias_rw = n.gyro_bias_sigma * std::sqrt(2.0 / tau_s);
  n.accel_bias_rw = n.accel_bias_sigma * std::sqrt(2.0 / tau_s);
  info.imu_unmodelled.gyro_scale = o.gyro_scale_std_ppm * 1e-6;
  info.imu_unmodelled.accel_scale = o.accel_scale_std_ppm * 1e-6;
  e.sigma_b_g.setConstant(o.initial_sigma_gyro_bias_deg_h > 0.0
                              ? o.initial_sigma_gyro_bias_deg_h * kDeg / 3600.0
                              : n.gyro_bias_sigma);
  e.sigma_b_a.setConstant(o.initial_sigma_accel_bias_mgal > 0.0
                              ? o.initial_sigma_accel_bias_mgal * kMgal
                              : n.accel_bias_sigma);

  info.name = o.name;
  info.model = "real";
  info.imu_grade = o.imu_grade;
  info.imu_rate_hz = o.imu.rate_hz;
  info.earth.flat_earth = false;
  info.earth.origin = e.pos;
  info.description = "KF-GINS/OB_GINS text files (" + files.imu + ", " + files.gnss +
                     (files.nav.empty() ? "" : ", " + files.nav) + "); " + rep.Lines().front();
  if (report) *report = rep;
  return d;
}

}  // namespace seanav::logs
