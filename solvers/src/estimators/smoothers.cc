// The factor-graph smoothers and the bound as estimators (solvers/smoother.h,
// docs/smoothers.md): `batch`, `window` and `crlb` share SmootherOptions.
#include <memory>
#include <stdexcept>
#include <utility>

#include "estimators.h"
#include "seanav/solvers/smoother.h"

namespace seanav::estimators {
namespace {

using RunFn = Trajectory (*)(const Dataset&, const SmootherOptions&);

class SmootherEstimator : public Estimator {
 public:
  SmootherEstimator(std::string name, RunFn run, SmootherOptions o)
      : name_(std::move(name)), run_(run), o_(std::move(o)) {}
  std::string name() const override { return name_; }
  OptionValues options() const override {
    SmootherOptions o = o_;
    OptionTable t;
    BindSmootherOptions(&o, &t);
    return t.Values();
  }
  Trajectory Run(const Dataset& d) const override {
    Trajectory t = run_(d, o_);
    t.estimator = name_;
    t.options = options();
    return t;
  }

 private:
  std::string name_;
  RunFn run_;
  SmootherOptions o_;
};

EstimatorInfo SmootherInfo(const std::string& name, const std::string& description, RunFn run) {
  return {name, description,
          [] {
            SmootherOptions o;
            OptionTable t;
            BindSmootherOptions(&o, &t);
            return t.List();
          },
          [name, run](const OptionValues& values) -> std::unique_ptr<Estimator> {
            SmootherOptions o;
            OptionTable t;
            BindSmootherOptions(&o, &t);
            t.Set(values);
            if (const std::string e = o.Validate(); !e.empty())
              throw std::invalid_argument("options: " + e);
            return std::make_unique<SmootherEstimator>(name, run, o);
          }};
}

Trajectory Batch(const Dataset& d, const SmootherOptions& o) { return RunBatch(d, o); }
Trajectory WindowRun(const Dataset& d, const SmootherOptions& o) { return RunWindow(d, o); }

}  // namespace

EstimatorInfo BatchSmoother() {
  return SmootherInfo("batch",
                      "the whole voyage as one least-squares problem in Ceres, from the rts "
                      "solution, with marginal covariances",
                      &Batch);
}

EstimatorInfo WindowSmoother() {
  return SmootherInfo("window",
                      "fixed-lag smoother in Ceres with marginalization: lagged estimates "
                      "(estimate.csv) and online ones (estimate_online.csv)",
                      &WindowRun);
}

EstimatorInfo Crlb() {
  return SmootherInfo("crlb",
                      "posterior Cramer-Rao bound of the smoothers' problem at the truth: "
                      "bound.csv (smoothing, filtering and lag sigmas), not an estimate",
                      &RunCrlb);
}

}  // namespace seanav::estimators
