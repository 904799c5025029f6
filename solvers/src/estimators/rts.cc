// `rts`: the Rauch-Tung-Striebel smoother over an eskf run (solvers/rts.h), the closed-loop
// reset accounted for. Its options are the filter's (eskf defaults); dense output re-propagates
// the mechanization from each smoothed epoch with its smoothed biases.
#include "seanav/solvers/rts.h"

#include <memory>
#include <vector>

#include "estimators.h"
#include "seanav/core/mechanization.h"

namespace seanav::estimators {
namespace {

using Vec15 = Vector15d;

class RtsEstimator : public Estimator {
 public:
  explicit RtsEstimator(const FilterOptions& o) : opt_(o) {}
  std::string name() const override { return "rts"; }
  OptionValues options() const override { return FilterOptionValues(opt_); }
  Trajectory Run(const Dataset& d) const override {
    FilterOptions fo = opt_;
    fo.dense_output = false;  // the filter's own dense output is not used: the pass makes one
    std::vector<SmootherEpoch> rec;
    Trajectory filt = RunFilter(d, fo, &rec);
    const EarthModel earth(ProcessingEarth(d, opt_));
    std::vector<RtsEpoch<NominalState, 15>> e(rec.size());
    for (std::size_t k = 0; k < rec.size(); ++k)
      e[k] = {rec[k].predicted, rec[k].updated, rec[k].P_predicted, rec[k].P_updated, rec[k].Phi};
    // Error a [-] b and state x [+] dx in the filter's convention (true minus estimate).
    auto minus = [&](const NominalState& a, const NominalState& b) {
      return ErrorBetween(earth, a, b);
    };
    auto plus = [&](const NominalState& x, const Vec15& dx) { return Retract(earth, x, dx); };
    std::vector<NominalState> xs;
    std::vector<ErrorCovariance> Ps;
    RtsSmooth<NominalState, 15>(e, minus, plus, &xs, &Ps);
    Trajectory t;
    t.estimator = name();
    t.options = options();
    t.innovations = filt.innovations;
    t.innovation_kinds = filt.innovation_kinds;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      t.epochs.push_back(ToEstimate(earth, xs[k], Ps[k]));
    }
    if (opt_.dense_output) Repropagate(d, xs, &t);
    return t;
  }

 private:
  // IMU-rate output: from each smoothed epoch, the mechanization with the smoothed biases up to
  // the next epoch (where the next smoothed state takes over).
  void Repropagate(const Dataset& d, const std::vector<NominalState>& xs, Trajectory* t) const {
    MechanizationOptions mo = opt_.mechanization;
    mo.earth = ProcessingEarth(d, opt_);
    const EarthModel earth(mo.earth);
    std::size_t k = 0;
    Strapdown ins(mo, xs[0].nav);
    TimeNs t_prev = d.info.initial.t;
    auto emit = [&](const NavState& s, const NominalState& b) {
      NominalState x = b;
      x.nav = s;
      t->dense.push_back(ToEstimate(earth, x));
    };
    emit(xs[0].nav, xs[0]);
    for (const ImuSample& s : d.imu) {
      ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
      TimeNs cur = t_prev;
      while (k + 1 < xs.size() && xs[k + 1].nav.t <= s.t) {
        const TimeNs te = xs[k + 1].nav.t;
        if (te > cur) {
          ImuIncrement p = inc.Part(te - cur);
          p.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
          p.dv -= xs[k].b_a * NsToSeconds(p.dt);
          ins.Step(p);
          cur = te;
        }
        ++k;
        ins.SetState(xs[k].nav);
      }
      if (s.t > cur) {
        ImuIncrement p = inc.Part(s.t - cur);
        p.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
        p.dv -= xs[k].b_a * NsToSeconds(p.dt);
        ins.Step(p);
      }
      emit(ins.state(), xs[k]);
      t_prev = s.t;
    }
  }
  FilterOptions opt_;
};

}  // namespace

EstimatorInfo Rts() {
  return {"rts", "Rauch-Tung-Striebel smoother over the eskf run (closed-loop reset accounted for)",
          [] {
            FilterOptions o = EskfOptions();
            OptionTable t;
            BindFilterOptions(&o, &t);
            return t.List();
          },
          [](const OptionValues& values) -> std::unique_ptr<Estimator> {
            return std::make_unique<RtsEstimator>(FilterOptionsWith(EskfOptions(), values));
          }};
}

}  // namespace seanav::estimators
