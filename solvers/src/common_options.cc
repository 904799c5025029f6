// CommonOptions: validation and the option table shared by the filters and the smoothers.
#include "seanav/solvers/common_options.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "seanav/core/error_state.h"

namespace seanav {

std::string CommonOptions::ValidateCommon() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (const std::string e = aiding.Validate(); !e.empty()) return e;
  if (!positive(unmodelled_correlation_time)) return "unmodelled_correlation_time must be > 0 s";
  if (!positive(bias_instability_time)) return "bias_instability_time must be > 0 s";
  if (const std::string e = imu_gap.Validate(); !e.empty()) return e;
  try {
    (void)LayoutOf(*this);
  } catch (const std::invalid_argument& e) {
    return std::string("calibration: ") + e.what();
  }
  if (!(calibration_tau > 0.0)) return "calibration_tau must be > 0 s (inf: random constants)";
  if (const std::string e = calibration_prior.Validate(); !e.empty())
    return "calibration_prior: " + e;
  if (!positive(key_interval) || key_interval > 60.0) return "key_interval must be in (0, 60] s";
  if (!(gate_probability >= 0.0) || !(gate_probability < 1.0))
    return "gate_probability must be in [0, 1)";
  if (reacquire_after != 0 && (reacquire_after < 3 || reacquire_after > 100))
    return "reacquire_after must be 0 (never) or in [3, 100] (a run of 2 has nothing to test)";
  if (!positive(reacquire_gap)) return "reacquire_gap must be > 0 s";
  if (!(reacquire_lockout >= 0.0) || !std::isfinite(reacquire_lockout))
    return "reacquire_lockout must be >= 0 s";
  return {};
}

StateLayout LayoutOf(const CommonOptions& o) { return StateLayout(o.calibration); }

Eigen::VectorXd CalibrationPrior(const StateLayout& layout, const ImuUnmodelledErrors& dataset,
                                 const CommonOptions& o) {
  Eigen::VectorXd sigma(layout.dim() - kErrorStateDim);
  for (const std::string& name : layout.CalibrationNames()) {
    std::vector<double> s;
    if (name == "lever_arm") {
      s.assign(3, o.calibration_prior_lever_arm);
    } else if (name == "time_offset") {
      s.assign(1, o.calibration_prior_time_offset);
    } else {
      s = CalibrationPriorSigma(name, o.calibration_prior);
      if (s.empty()) s = CalibrationPriorSigma(name, dataset);
      if (s.empty())
        throw std::invalid_argument("calibration block '" + name +
                                    "' has no prior: the data set's imu.unmodelled states no " +
                                    name + " and the option calibration_prior_" + name + " is 0");
    }
    const int off = layout.Offset(name) - kErrorStateDim;
    for (std::size_t i = 0; i < s.size(); ++i) sigma(off + static_cast<int>(i)) = s[i];
  }
  return sigma;
}

namespace {

// A list option's names: separated by ',' or '+' (seanav-mc's estimator specs split on commas),
// blanks around each trimmed, empty items skipped.
std::vector<std::string> SplitNames(const std::string& text) {
  std::vector<std::string> names;
  std::string list = text;
  std::replace(list.begin(), list.end(), '+', ',');
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) names.push_back(item.substr(b, e - b + 1));
  }
  return names;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

void BindCommonOptions(CommonOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Bool("use_position", &o->use_position, "GNSS positions (filter updates, smoother factors)");
  t->Bool("use_velocity", &o->use_velocity, "GNSS velocities (when the data set has them)");
  t->Bool("use_lever_arm", &o->use_lever_arm,
          "the antenna at its lever arm (false: at the IMU, as the paper)");
  t->Custom(
      {"use", "list", "", "measurement kind names, ',' or '+' between; 'all'",
       "the measurement kinds used (gnss_position, gnss_velocity, the data set's series, "
       "zero_velocity, ...: seanav-run --list names them); all: every kind",
       "all"},
      [o](const std::string& text) {
        std::vector<std::string> names = SplitNames(text);
        if (names.empty())
          throw std::invalid_argument("option 'use': expected kind names or 'all', got '" + text +
                                      "'");
        if (names.size() == 1 && names[0] == "all") names.clear();
        o->use = names;
      },
      [o] { return o->use.empty() ? std::string("all") : JoinNames(o->use); });
  BindAidingOptions(&o->aiding, t);
  t->Bool("unmodelled_noise", &o->unmodelled_noise,
          "process or preintegration noise, bias random walk and bias prior for the data set's "
          "imu.unmodelled errors, and GNSS weights for its gnss.correlated errors");
  BindUnmodelledTimes(&o->unmodelled_correlation_time, &o->bias_instability_time, t);
  BindImuGap(&o->imu_gap, t);
  t->Custom(
      {"calibration", "list", "", "block names, ',' or '+' between",
       "calibration blocks estimated beside the 15 (gyro_scale, accel_scale, "
       "gyro_misalignment, accel_misalignment, gyro_g_sensitivity; 'imu': those five; "
       "lever_arm, time_offset: corrections to the data set's); empty: none",
       ""},
      [o](const std::string& text) {
        // "imu" stands for the five IMU blocks.
        std::vector<std::string> names;
        for (const std::string& name : SplitNames(text)) {
          if (name == "imu") {
            for (const char* n : {"gyro_scale", "accel_scale", "gyro_misalignment",
                                  "accel_misalignment", "gyro_g_sensitivity"})
              names.push_back(n);
          } else {
            names.push_back(name);
          }
        }
        try {
          (void)StateLayout(names);
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument("option 'calibration': expected block names, got '" + text +
                                      "': " + e.what());
        }
        o->calibration = names;
      },
      [o] { return JoinNames(o->calibration); });
  t->Custom(
      {"calibration_tau", "number", "s", "> 0 or inf",
       "calibration elements as Gauss-Markov processes of this correlation time (inf: "
       "random constants)",
       ""},
      [o](const std::string& text) {
        const char* b = text.c_str();
        char* end = nullptr;
        const double x =
            text == "inf" ? std::numeric_limits<double>::infinity() : std::strtod(b, &end);
        if (text != "inf" &&
            (text.empty() || end != b + text.size() || !(x > 0.0) || !std::isfinite(x)))
          throw std::invalid_argument(
              "option 'calibration_tau': expected a number > 0 (s) or inf, got '" + text + "'");
        o->calibration_tau = x;
      },
      [o] {
        return std::isinf(o->calibration_tau) ? std::string("inf")
                                              : OptionNumberText(o->calibration_tau);
      });
  t->Number("calibration_prior_gyro_scale", &o->calibration_prior.gyro_scale, "",
            "prior sigma of each gyro scale-factor error (0: the data set's imu.unmodelled)", 0.0,
            inf);
  t->Number("calibration_prior_accel_scale", &o->calibration_prior.accel_scale, "",
            "prior sigma of each accelerometer scale-factor error (0: the data set's)", 0.0, inf);
  t->Number("calibration_prior_gyro_misalignment", &o->calibration_prior.gyro_misalignment, "rad",
            "prior sigma of each gyro cross-axis term (0: the data set's)", 0.0, inf);
  t->Number("calibration_prior_accel_misalignment", &o->calibration_prior.accel_misalignment, "rad",
            "prior sigma of each accelerometer cross-axis term (0: the data set's)", 0.0, inf);
  t->Number("calibration_prior_gyro_g_sensitivity", &o->calibration_prior.gyro_g_sensitivity,
            "(rad/s)/(m/s^2)", "prior sigma of each gyro g-sensitivity term (0: the data set's)",
            0.0, inf);
  t->Number("calibration_prior_lever_arm", &o->calibration_prior_lever_arm, "m",
            "prior sigma of each element of the lever_arm block (a correction to the data set's "
            "gnss lever arm)",
            0.0, inf, true);
  t->Number("calibration_prior_time_offset", &o->calibration_prior_time_offset, "s",
            "prior sigma of the time_offset block (a correction to the IMU-GNSS offset the data "
            "set applied)",
            0.0, inf, true);
  t->Number("key_interval", &o->key_interval, "s",
            "longest step between states (rts: smoothed epochs) inside a gap of the measurements",
            0.0, 60.0, true);
  t->Number("gate_probability", &o->gate_probability, "",
            "chi-square gate of each measurement with its dof (filter, window: against the "
            "prediction; batch: against the rts start, then its own solution); 0 = no gate",
            0.0, 1.0, false, true);
  t->Integer("reacquire_after", &o->reacquire_after,
             "filters, window: re-acquire after this many consecutive refused measurements of a "
             "kind (0 = never, else >= 3; batch and crlb do not re-acquire)",
             0, 100);
  t->Number("reacquire_gap", &o->reacquire_gap, "s",
            "a run of rejections this long after the kind's last accepted measurement follows "
            "an outage and may re-acquire at once",
            0.0, inf, true);
  t->Number("reacquire_lockout", &o->reacquire_lockout, "s",
            "a run inside a continuing stream of measurements may re-acquire after this long", 0.0,
            inf);
}

}  // namespace seanav
