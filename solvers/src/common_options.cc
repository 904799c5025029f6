// CommonOptions: validation and the option table shared by the filters and the smoothers.
#include "seanav/solvers/common_options.h"

#include <cmath>
#include <limits>

namespace seanav {

std::string CommonOptions::ValidateCommon() const {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (const std::string e = aiding.Validate(); !e.empty()) return e;
  if (!positive(unmodelled_correlation_time)) return "unmodelled_correlation_time must be > 0 s";
  if (!positive(bias_instability_time)) return "bias_instability_time must be > 0 s";
  if (const std::string e = imu_gap.Validate(); !e.empty()) return e;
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

void BindCommonOptions(CommonOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Bool("use_position", &o->use_position, "GNSS positions (filter updates, smoother factors)");
  t->Bool("use_velocity", &o->use_velocity, "GNSS velocities (when the data set has them)");
  t->Bool("use_lever_arm", &o->use_lever_arm,
          "the antenna at its lever arm (false: at the IMU, as the paper)");
  BindAidingOptions(&o->aiding, t);
  t->Bool("unmodelled_noise", &o->unmodelled_noise,
          "process or preintegration noise, bias random walk and bias prior for the data set's "
          "imu.unmodelled errors, and GNSS weights for its gnss.correlated errors");
  BindUnmodelledTimes(&o->unmodelled_correlation_time, &o->bias_instability_time, t);
  BindImuGap(&o->imu_gap, t);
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
