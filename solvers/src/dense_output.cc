#include "dense_output.h"

#include <cmath>

#include "seanav/core/imu_faults.h"

namespace seanav::internal {

void DenseFromStates(const Dataset& d, const MechanizationOptions& mo,
                     const std::vector<NominalState>& xs, Trajectory* t,
                     const std::vector<ImuCalibration>* calibration) {
  if (xs.empty()) return;
  const EarthModel earth(mo.earth);
  std::size_t k = 0;
  Strapdown ins(mo, xs[0].nav);
  TimeNs t_prev = xs[0].nav.t;
  // The rows of the current interval (xs[k], xs[k + 1]], as the mechanization gives them from
  // xs[k]; flushed when xs[k + 1] is reached.
  std::vector<NavState> pending;
  // From xs[k] the mechanization with xs[k]'s biases reaches xs[k + 1]'s time away from xs[k + 1]
  // by e = xs[k + 1] (-) its end (the smoothed states are consistent with the IMU only to their
  // process noise). A row at time t of the interval is moved by the share of e its time has run,
  // w = (t - t_k) / (t_k+1 - t_k), and its biases go from xs[k]'s to xs[k + 1]'s the same way:
  // the output is continuous at every state, and between states it is the mechanization's with
  // a correction that grows smoothly (a jump of a few cm per IMU row inside a 1 s key interval
  // was up to 1.8 m before, where the next state took over at once).
  const auto flush = [&](const NavState& end) {
    const NominalState& a = xs[k];
    NominalState reached = a;
    reached.nav = end;
    const bool have_next = k + 1 < xs.size();
    const Vector15d e = have_next ? ErrorBetween(earth, xs[k + 1], reached) : Vector15d::Zero();
    const double span = have_next ? static_cast<double>(xs[k + 1].nav.t - a.nav.t) : 1.0;
    for (const NavState& s : pending) {
      const double w = have_next && span > 0.0 ? static_cast<double>(s.t - a.nav.t) / span : 0.0;
      NominalState x = a;
      x.nav = s;
      x = Retract(earth, x, w * e);
      x.nav.t = s.t;
      t->dense.push_back(ToEstimate(earth, x));
    }
    pending.clear();
  };
  // An IMU gap's row in steps of the data set's interval, as the estimators propagate it.
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  auto step = [&](const ImuIncrement& part) {
    for (const ImuIncrement& p : SplitImuGap(part, nominal, ImuGapOptions{})) {
      ImuIncrement c = p;
      if (calibration) {
        ImuBias b;
        b.gyro = xs[k].b_g;
        b.accel = xs[k].b_a;
        CorrectImuIncrement((*calibration)[k], b, NsToSeconds(p.dt), p.dtheta, p.dv, &c.dtheta,
                            &c.dv);
      } else {
        c.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
        c.dv -= xs[k].b_a * NsToSeconds(p.dt);
      }
      ins.Step(c);
    }
  };
  t->dense.push_back(ToEstimate(earth, xs[0]));
  for (const ImuSample& s : d.imu) {
    if (s.t <= t_prev) continue;
    const ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
    TimeNs cur = t_prev;
    while (k + 1 < xs.size() && xs[k + 1].nav.t <= s.t) {
      const TimeNs te = xs[k + 1].nav.t;
      if (te > cur) {
        step(inc.Part(te - cur));
        cur = te;
      }
      flush(ins.state());
      ++k;
      ins.SetState(xs[k].nav);
    }
    if (s.t > cur) step(inc.Part(s.t - cur));
    pending.push_back(ins.state());
    t_prev = s.t;
  }
  flush(ins.state());
}

}  // namespace seanav::internal
