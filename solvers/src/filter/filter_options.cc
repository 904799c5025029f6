// FilterOptions: validation, the option table (seanav-run --set, --list) and the presets.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "seanav/solvers/eskf.h"

namespace seanav {

std::string FilterOptions::Validate() const {
  if (const std::string e = ValidateCommon(); !e.empty()) return e;
  if (const std::string e = mechanization.Validate(); !e.empty()) return e;
  if (!noise_from_dataset)
    if (const std::string e = noise.Validate(); !e.empty()) return e;
  if (!(covariance_interval >= 0.0) || covariance_interval > 1.0)
    return "covariance_interval must be in [0, 1] s";
  if (!(reacquire_span > 0.0) || !std::isfinite(reacquire_span))
    return "reacquire_span must be > 0 s";
  if (!(reacquire_probability > 0.0) || !(reacquire_probability < 1.0))
    return "reacquire_probability must be in (0, 1)";
  if (!(reacquire_attitude_sigma > 0.0) || !std::isfinite(reacquire_attitude_sigma))
    return "reacquire_attitude_sigma must be > 0 rad";
  if (const std::string e = unmodelled.Validate(); !e.empty()) return "unmodelled errors: " + e;
  if (record_for_smoother && !updates) return "record_for_smoother needs updates";
  return {};
}

void BindFilterOptions(FilterOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Custom(
      {"vertical_channel", "free|hold", "", "",
       "free: integrate height and down velocity; hold: keep the height (a ship at sea)", ""},
      [o](const std::string& v) {
        if (v == "free") {
          o->mechanization.vertical = VerticalChannel::kFree;
        } else if (v == "hold") {
          o->mechanization.vertical = VerticalChannel::kHold;
        } else {
          throw std::invalid_argument(
              "option 'vertical_channel': expected one of free|hold, "
              "got '" +
              v + "'");
        }
      },
      [o] {
        return std::string(o->mechanization.vertical == VerticalChannel::kFree ? "free" : "hold");
      });
  t->Bool("coning_correction", &o->mechanization.coning_correction,
          "two-sample coning correction of the attitude update");
  t->Bool("sculling_correction", &o->mechanization.sculling_correction,
          "two-sample sculling correction of the velocity update");
  t->Custom(
      {"max_imu_interval", "number", "s", "(0, 10]",
       "longest IMU row interval accepted (a longer gap is an error)", ""},
      [o](const std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || !(x > 0.0) || !(x <= 10.0))
          throw std::invalid_argument(
              "option 'max_imu_interval': expected a number in (0, 10] (s), got '" + v + "'");
        o->mechanization.max_interval = SecondsToNs(x);
      },
      [o] { return OptionNumberText(NsToSeconds(o->mechanization.max_interval)); });
  t->Bool("force_flat_earth", &o->force_flat_earth,
          "process in flat-Earth NED at the data set's origin whatever the data set says");
  t->Bool("noise_from_dataset", &o->noise_from_dataset,
          "take the IMU noise densities from dataset.yaml (else from the four options below)");
  t->Number("gyro_noise", &o->noise.gyro_noise, "rad/s/sqrt(Hz)",
            "gyro white noise density (used when noise_from_dataset is false)", 0.0, inf);
  t->Number("accel_noise", &o->noise.accel_noise, "m/s^2/sqrt(Hz)",
            "accelerometer white noise density (noise_from_dataset false)", 0.0, inf);
  t->Number("gyro_bias_rw", &o->noise.gyro_bias_rw, "rad/s^2/sqrt(Hz)",
            "gyro bias random-walk density (noise_from_dataset false)", 0.0, inf);
  t->Number("accel_bias_rw", &o->noise.accel_bias_rw, "m/s^3/sqrt(Hz)",
            "accelerometer bias random-walk density (noise_from_dataset false)", 0.0, inf);
  t->Number("covariance_interval", &o->covariance_interval, "s",
            "longest covariance sub-interval; 0 propagates the covariance at every IMU row", 0.0,
            1.0);
  t->Bool("second_order", &o->second_order,
          "Phi = I + F T + (F T)^2/2 and the second-order Van Loan Q (false: I + F T, Qc T)");
  BindCommonOptions(o, t);
  t->Bool("hold_heading_at_rest", &o->hold_heading_at_rest,
          "updates inside a rest window leave the heading untouched (it is unobservable there)");
  t->Bool("joseph", &o->joseph,
          "Joseph-form covariance update (false: P = (I - K H) P, as the paper)");
  t->Number("reacquire_span", &o->reacquire_span, "s",
            "longest time from the first to the last measurement of a re-acquisition run", 0.0, inf,
            true);
  t->Number("reacquire_probability", &o->reacquire_probability, "",
            "chi-square probability of the run's consistency test", 0.0, 1.0, true, true);
  t->Number("reacquire_attitude_sigma", &o->reacquire_attitude_sigma, "rad",
            "a re-acquisition that only attitude can explain grows its covariance to no sigma "
            "beyond this (or its own, if larger)",
            0.0, inf, true);
  t->Bool("updates", &o->updates, "measurement updates (false: dead reckoning)");
  t->Bool("dense_output", &o->dense_output,
          "also output the nominal state at every IMU row (estimate_dense.csv)");
}

FilterOptions EskfOptions() { return FilterOptions{}; }

FilterOptions RtsFilterOptions() {
  FilterOptions o;
  o.hold_heading_at_rest = false;
  return o;
}

FilterOptions PaperEkfOptions() {
  FilterOptions o;
  o.force_flat_earth = true;       // the paper works in a flat-Earth NED frame
  o.covariance_interval = 0.0;     // P = Phi P Phi^T + Q at every IMU step
  o.second_order = false;          // Phi = I + F dt, Q = Qc dt
  o.use_velocity = false;          // GPS position updates only
  o.use_lever_arm = false;         // the paper's antenna is at the IMU
  o.joseph = false;                // P = (I - K H) P
  o.gate_probability = 0.0;        // no innovation gate
  o.reacquire_after = 0;           // nor a re-acquisition rule
  o.unmodelled_noise = false;      // the paper's process noise is white noise and random walks
  o.aiding.zero_velocity = false;  // nor stationary updates
  o.aiding.zero_angular_rate = false;
  o.hold_heading_at_rest = false;
  return o;
}

FilterOptions InsOptions() {
  FilterOptions o;
  o.updates = false;
  return o;
}

}  // namespace seanav
