#include "seanav/solvers/aiding.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace seanav {

namespace {

// An option that is `auto` (the platform's value) or a number in [0, inf).
void AutoNumber(OptionTable* t, const std::string& name, std::optional<double>* field,
                const std::string& unit, const std::string& help) {
  t->Custom(
      {name, "auto|number", unit, "auto, or >= 0", help, ""},
      [name, field](const std::string& v) {
        if (v == "auto") {
          field->reset();
          return;
        }
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || !(x >= 0.0) || !std::isfinite(x))
          throw std::invalid_argument("option '" + name +
                                      "': expected auto or a number >= 0, got '" + v + "'");
        *field = x;
      },
      [field] { return *field ? OptionNumberText(**field) : std::string("auto"); });
}

void AutoBool(OptionTable* t, const std::string& name, std::optional<bool>* field,
              const std::string& help) {
  t->Custom(
      {name, "auto|true|false", "", "", help, ""},
      [name, field](const std::string& v) {
        if (v == "auto")
          field->reset();
        else if (v == "true" || v == "1")
          *field = true;
        else if (v == "false" || v == "0")
          *field = false;
        else
          throw std::invalid_argument("option '" + name + "': expected auto, true or false, got '" +
                                      v + "'");
      },
      [field] { return *field ? std::string(**field ? "true" : "false") : std::string("auto"); });
}

}  // namespace

StationarityOptions AidingOptions::Stationarity(Platform p) const {
  StationarityOptions s = StationarityOptions::ForPlatform(p);
  s.window_s = rest_window;
  if (rest_gyro_threshold) s.gyro_threshold_rad_s = *rest_gyro_threshold;
  if (rest_accel_threshold) s.accel_threshold_m_s2 = *rest_accel_threshold;
  s.gnss_speed_threshold_m_s = rest_gnss_speed;
  if (rest_imu_only) s.imu_only = *rest_imu_only;
  return s;
}

std::string AidingOptions::Validate() const {
  if (!(zero_velocity_sigma > 0.0) || !std::isfinite(zero_velocity_sigma))
    return "zero_velocity_sigma must be > 0 m/s";
  if (const std::string e = Stationarity(Platform::kLand).Validate(); !e.empty()) return e;
  if (!(nonholonomic_sigma > 0.0) || !std::isfinite(nonholonomic_sigma))
    return "nonholonomic_sigma must be > 0 m/s";
  if (!(nonholonomic_rate > 0.0) || nonholonomic_rate > 1000.0)
    return "nonholonomic_rate must be in (0, 1000] Hz";
  if (!(nonholonomic_max_rate > 0.0) || !std::isfinite(nonholonomic_max_rate))
    return "nonholonomic_max_rate must be > 0 rad/s";
  return {};
}

void BindAidingOptions(AidingOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Bool("zero_velocity", &o->zero_velocity,
          "zero-velocity updates (ZUPT) where the platform is found at rest");
  t->Bool("zero_angular_rate", &o->zero_angular_rate,
          "zero-angular-rate updates (ZARU: the gyro biases) where the platform is found at rest");
  t->Number("zero_velocity_sigma", &o->zero_velocity_sigma, "m/s",
            "1-sigma of the ZUPT, per axis (the rocking of a platform at rest)", 0.0, inf, true);
  t->Number("rest_window", &o->rest_window, "s",
            "the rest detector's window (its updates come once per window)", 0.0, 60.0, true);
  AutoNumber(t, "rest_gyro_threshold", &o->rest_gyro_threshold, "rad/s",
             "largest spread of the 0.1 s gyro means in a rest window (auto: land 0.01, vessel "
             "0.002)");
  AutoNumber(t, "rest_accel_threshold", &o->rest_accel_threshold, "m/s^2",
             "largest spread of the 0.1 s specific-force means in a rest window (auto: land 0.2, "
             "vessel 0.02)");
  t->Number("rest_gnss_speed", &o->rest_gnss_speed, "m/s", "largest GNSS speed in a rest window",
            0.0, inf);
  AutoBool(t, "rest_imu_only", &o->rest_imu_only,
           "a rest window without GNSS may be found by the IMU alone (auto: land only)");
  t->Bool("nonholonomic", &o->nonholonomic,
          "non-holonomic constraint of a wheeled land vehicle (refused for a vessel)");
  t->Number("nonholonomic_sigma", &o->nonholonomic_sigma, "m/s",
            "1-sigma of the lateral and vertical body velocity", 0.0, inf, true);
  t->Number("nonholonomic_rate", &o->nonholonomic_rate, "Hz", "rate of the constraint's rows", 0.0,
            1000.0, true);
  t->Number("nonholonomic_max_rate", &o->nonholonomic_max_rate, "rad/s",
            "no constraint where the body turns faster than this", 0.0, inf, true);
}

std::vector<MeasurementSeries> AidingSeries(const Dataset& d, const AidingOptions& o,
                                            std::vector<RestWindow>* rest_out) {
  if (const std::string e = o.Validate(); !e.empty())
    throw std::invalid_argument("aiding options: " + e);
  std::vector<MeasurementSeries> out;
  std::vector<RestWindow> rest;
  rest = DetectRest(d, o.Stationarity(d.info.platform));
  if (o.zero_velocity) {
    MeasurementSeries s;
    s.kind = "zero_velocity";
    const double v = o.zero_velocity_sigma * o.zero_velocity_sigma;
    for (const RestWindow& r : rest)
      if (r.rest)
        s.rows.push_back({r.t_end, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * v});
    if (!s.rows.empty()) out.push_back(std::move(s));
  }
  if (o.zero_angular_rate) {
    MeasurementSeries s;
    s.kind = "zero_angular_rate";
    // The mean's variance over the window, at least the white noise's: N^2 / T.
    const double n = d.info.imu_noise.gyro_noise;
    for (const RestWindow& r : rest) {
      if (!r.rest) continue;
      const double T = NsToSeconds(r.t_end - r.t_start);
      const Eigen::Vector3d var = r.var_mean_w_b.cwiseMax(n * n / T);
      s.rows.push_back({r.t_end, r.mean_w_b, Eigen::Matrix3d(var.asDiagonal())});
    }
    if (!s.rows.empty()) out.push_back(std::move(s));
  }
  if (o.nonholonomic) {
    if (d.info.platform == Platform::kVessel)
      throw std::invalid_argument(
          "the non-holonomic constraint holds for a wheeled land vehicle; the data set declares "
          "a vessel (dataset.yaml platform), which drifts and heaves");
    MeasurementSeries s;
    s.kind = "nonholonomic";
    const TimeNs step = SecondsToNs(1.0 / o.nonholonomic_rate);
    const double var = o.nonholonomic_sigma * o.nonholonomic_sigma;
    std::size_t i = 0;
    for (TimeNs t = d.info.initial.t + step; !d.imu.empty() && t <= d.imu.back().t; t += step) {
      // The IMU rows in (t - step, t]: their mean turn rate.
      while (i < d.imu.size() && d.imu[i].t <= t - step) ++i;
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      int k = 0;
      for (std::size_t j = i; j < d.imu.size() && d.imu[j].t <= t; ++j, ++k) w += d.imu[j].w_b;
      if (k == 0 || (w / k).norm() > o.nonholonomic_max_rate) continue;
      s.rows.push_back({t, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * var});
    }
    out.push_back(std::move(s));
  }
  if (rest_out) *rest_out = std::move(rest);
  return out;
}

}  // namespace seanav
