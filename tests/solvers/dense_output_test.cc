// The smoothers' dense output (docs/smoothers.md, "Dense output") on harbour with a 90 s GNSS
// outage: no step from one IMU row to the next that the motion does not explain (the old output
// jumped where the next state took over), and rts smoothing the outage from both sides as batch
// does (its record's key epochs), where it used to re-propagate forward like the filter
// (measured: rts and batch 0.455 m in the outage, window 6.8 m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "seanav/core/earth.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

const Dataset& HarbourWithOutage() {
  static const Dataset d = [] {
    sim::Scenario sc =
        sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml");
    sc.gnss_errors.outages = {{300.0, 390.0}};
    sim::SimulationOptions so;
    so.seed = 2;
    return sim::Simulate(sc, so);
  }();
  return d;
}

// The largest step between consecutive dense rows beyond what their velocities explain:
// |p_{i+1} - p_i - (v_i + v_{i+1}) / 2 dt| (m, NED at row i).
double WorstUnexplainedStep(const Trajectory& t) {
  double worst = 0.0;
  for (std::size_t i = 1; i < t.dense.size(); ++i) {
    const StateEstimate& a = t.dense[i - 1];
    const StateEstimate& b = t.dense[i];
    const double dt = NsToSeconds(b.t - a.t);
    const Eigen::Vector3d dp = earth::NedDifference(b.pos, a.pos);
    worst = std::max(worst, (dp - 0.5 * (a.v_n + b.v_n) * dt).norm());
  }
  return worst;
}

double WorstInOutage(const Trajectory& t, const Dataset& d) {
  double m = 0.0;
  for (const eval::EpochError& x : eval::ComputeDenseErrors(t, d.truth, d.info.earth).epochs)
    if (x.t > SecondsToNs(300.0) && x.t < SecondsToNs(390.0)) m = std::max(m, x.horizontal);
  return m;
}

TEST(DenseOutput, ContinuousForEverySmootherAndRtsBridgesTheOutageAsBatch) {
  const Dataset& d = HarbourWithOutage();
  double rts_worst = 0.0, batch_worst = 0.0;
  for (const std::string name : {"rts", "window", "batch"}) {
    const Trajectory t = MakeEstimator(name, {{"dense_output", "true"}})->Run(d);
    ASSERT_EQ(t.dense.size(), d.imu.size() + 1) << name;
    const double step = WorstUnexplainedStep(t), outage = WorstInOutage(t, d);
    std::printf(
        "[figure] %s: largest unexplained step between IMU rows %.4f m; largest error "
        "in the 90 s outage %.3f m\n",
        name.c_str(), step, outage);
    // At 100 Hz a row of a 4 m/s voyage moves 4 cm; its velocity explains that to a fraction of
    // a millimetre (the trapezoid's error), plus the spread correction's share of a row. The
    // window's lagged states are each estimated from its own 10 s of data: the last to leave
    // the window before the GNSS returns at 390 s is 6 m from the next, which saw the fixes. The
    // dense output spreads that over the second between them, 6 cm a row (before, the next
    // state took over at one row: a jump of 6 m).
    EXPECT_LT(step, name == "window" ? 0.1 : 0.005) << name;
    if (name == "rts") rts_worst = outage;
    if (name == "batch") batch_worst = outage;
  }
  EXPECT_LT(rts_worst, 1.5 * batch_worst);
}

}  // namespace
}  // namespace seanav
