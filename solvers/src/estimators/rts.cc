// `rts`: the Rauch-Tung-Striebel smoother over an eskf run (solvers/rts.h), the closed-loop
// reset accounted for. Its options are the filter's (eskf defaults but hold_heading_at_rest:
// RtsFilterOptions). The filter's record holds key epochs every key_interval inside gaps of the
// measurements, so a gap is smoothed from both sides; the dense output runs the mechanization
// from each smoothed state (key epochs included) and closes on the next (DenseFromStates).
#include "seanav/solvers/rts.h"

#include <memory>
#include <vector>

#include "../dense_output.h"
#include "estimators.h"
#include "seanav/core/imu_calibration.h"
#include "seanav/core/mechanization.h"

namespace seanav::estimators {
namespace {

using VecX = Eigen::VectorXd;

// The smoothed state: the nominal state and the calibration estimates (empty without blocks).
struct RtsState {
  NominalState x;
  VecX calibration;
};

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
    std::vector<RtsEpoch<RtsState, Eigen::Dynamic>> e(rec.size());
    for (std::size_t k = 0; k < rec.size(); ++k)
      e[k] = {{rec[k].predicted, rec[k].calibration_predicted},
              {rec[k].updated, rec[k].calibration_updated},
              rec[k].P_predicted,
              rec[k].P_updated,
              rec[k].Phi};
    // Error a [-] b and state x [+] dx in the filter's convention (true minus estimate; the
    // calibration blocks are Euclidean).
    const Eigen::Index n = filt.layout.dim(), nc = n - kErrorStateDim;
    auto minus = [&](const RtsState& a, const RtsState& b) {
      VecX dx(n);
      dx.head<15>() = ErrorBetween(earth, a.x, b.x);
      dx.tail(nc) = a.calibration - b.calibration;
      return dx;
    };
    auto plus = [&](const RtsState& s, const VecX& dx) {
      return RtsState{Retract(earth, s.x, dx.head<15>()), s.calibration + dx.tail(nc)};
    };
    std::vector<RtsState> ss;
    std::vector<Eigen::MatrixXd> Ps;
    RtsSmooth<RtsState, Eigen::Dynamic>(e, minus, plus, &ss, &Ps);
    std::vector<NominalState> xs(ss.size());
    std::vector<ImuCalibration> cal(nc > 0 ? ss.size() : 0);
    for (std::size_t k = 0; k < ss.size(); ++k) {
      xs[k] = ss[k].x;
      if (nc > 0) cal[k] = ImuCalibrationFrom(filt.layout, ss[k].calibration);
    }
    Trajectory t;
    t.estimator = name();
    t.layout = filt.layout;
    t.options = options();
    t.innovations = filt.innovations;
    t.innovation_kinds = filt.innovation_kinds;
    // The output epochs are the filter's (the key epochs inside gaps only reach the dense
    // output, where they make the gap smoothed from both sides).
    for (std::size_t k = 0; k < xs.size(); ++k)
      if (!rec[k].key) t.epochs.push_back(ToEstimate(earth, xs[k], Ps[k], ss[k].calibration));
    if (opt_.dense_output) {
      MechanizationOptions mo = opt_.mechanization;
      mo.earth = ProcessingEarth(d, opt_);
      internal::DenseFromStates(d, mo, xs, &t, nc > 0 ? &cal : nullptr);
    }
    return t;
  }

 private:
  FilterOptions opt_;
};

}  // namespace

EstimatorInfo Rts() {
  return {"rts", "Rauch-Tung-Striebel smoother over the eskf run (closed-loop reset accounted for)",
          [] {
            FilterOptions o = RtsFilterOptions();
            OptionTable t;
            BindFilterOptions(&o, &t);
            return t.List();
          },
          [](const OptionValues& values) -> std::unique_ptr<Estimator> {
            return std::make_unique<RtsEstimator>(FilterOptionsWith(RtsFilterOptions(), values));
          }};
}

}  // namespace seanav::estimators
