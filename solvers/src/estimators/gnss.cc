// `gnss`: the GNSS fixes alone, the paper's "GPS" curve: positions (and velocities) of the
// antenna with their sigmas, scored against the antenna's truth. No options.
#include <memory>

#include "estimators.h"

namespace seanav::estimators {
namespace {

class GnssOnlyEstimator : public Estimator {
 public:
  std::string name() const override { return "gnss"; }
  OptionValues options() const override { return {}; }
  Trajectory Run(const Dataset& d) const override {
    Trajectory t;
    t.estimator = name();
    t.antenna_positions = true;
    t.has_attitude = false;
    t.has_biases = false;
    t.has_velocity = d.info.gnss.velocity;
    for (const GnssFix& f : d.gnss) {
      EstimateEpoch e;
      e.t = f.t;
      e.pos = f.pos;
      e.v_n = f.v_n;
      e.P.block<3, 3>(kPos, kPos) = f.PositionCovariance();
      if (f.has_velocity) e.P.block<3, 3>(kVel, kVel) = f.VelocityCovariance();
      e.has_covariance = true;
      t.epochs.push_back(e);
    }
    return t;
  }
};

}  // namespace

EstimatorInfo GnssOnly() {
  return {"gnss",
          "the GNSS fixes alone (the paper's GPS curve), scored against the antenna's truth",
          [] { return std::vector<OptionInfo>{}; },
          [](const OptionValues& values) -> std::unique_ptr<Estimator> {
            OptionTable none;
            none.Set(values);  // any key is unknown: the error names it
            return std::make_unique<GnssOnlyEstimator>();
          }};
}

}  // namespace seanav::estimators
