#include "dense_output.h"

#include <cmath>

#include "seanav/core/imu_faults.h"

namespace seanav::internal {

void DenseFromStates(const Dataset& d, const MechanizationOptions& mo,
                     const std::vector<NominalState>& xs, Trajectory* t) {
  if (xs.empty()) return;
  const EarthModel earth(mo.earth);
  std::size_t k = 0;
  Strapdown ins(mo, xs[0].nav);
  TimeNs t_prev = xs[0].nav.t;
  auto emit = [&](const NavState& s, const NominalState& b) {
    NominalState x = b;
    x.nav = s;
    t->dense.push_back(ToEstimate(earth, x));
  };
  // An IMU gap's row in steps of the data set's interval, as the estimators propagate it.
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  auto step = [&](const ImuIncrement& part) {
    for (const ImuIncrement& p : SplitImuGap(part, nominal, ImuGapOptions{})) {
      ImuIncrement c = p;
      c.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
      c.dv -= xs[k].b_a * NsToSeconds(p.dt);
      ins.Step(c);
    }
  };
  emit(xs[0].nav, xs[0]);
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
      ++k;
      ins.SetState(xs[k].nav);
    }
    if (s.t > cur) step(inc.Part(s.t - cur));
    emit(ins.state(), xs[k]);
    t_prev = s.t;
  }
}

}  // namespace seanav::internal
