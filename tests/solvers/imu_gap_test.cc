// Propagation across an IMU gap (core/imu_faults.h, docs/estimators.md "IMU gaps"): 4 s of IMU
// rows dropped inside a GNSS outage. The filter's extra error at the first fix after it is
// within the free-inertial bound of the motion the held row missed, its covariance admits that
// fix (not gated), and every estimator is back on its no-gap result a minute later.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "seanav/core/imu_faults.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml";
}

double Seconds(const Dataset& d, TimeNs t) { return NsToSeconds(t - d.info.initial.t); }

TEST(ImuGap, EveryEstimatorPropagatesAcrossAndReconverges) {
  sim::Scenario sc = sim::LoadScenario(ScenarioPath("coastal"));
  sc.segments.resize(3);  // 370 s: a cruise, a 45 deg turn at 1 deg/s, a cruise
  sim::SimulationOptions so;
  so.truth_rate_hz = 10.0;
  so.seed = 4;
  Dataset ref = sim::Simulate(sc, so);
  // A GNSS outage over (199, 206] s, in both data sets.
  ref.gnss.erase(std::remove_if(ref.gnss.begin(), ref.gnss.end(),
                                [&](const GnssFix& f) {
                                  return Seconds(ref, f.t) > 199.0 && Seconds(ref, f.t) < 206.5;
                                }),
                 ref.gnss.end());
  // The gap: rows in (200, 204] s dropped.
  Dataset gap = ref;
  const auto in_gap = [&](const ImuSample& s) {
    return Seconds(ref, s.t) > 200.0 + 1e-9 && Seconds(ref, s.t) < 204.0 + 1e-9;
  };
  gap.imu.erase(std::remove_if(gap.imu.begin(), gap.imu.end(), in_gap), gap.imu.end());
  ASSERT_EQ(ref.imu.size() - gap.imu.size(), 400u);
  const ImuFaultReport faults = DetectImuFaults(gap.imu, gap.info.initial.t);
  ASSERT_EQ(faults.faults.size(), 1u);
  EXPECT_EQ(faults.faults[0].rows, 400u);

  // The free-inertial bound of what the held row (the first after the gap) misses: rate and
  // specific force errors at most dw, df over T; then tau s more to the first fix.
  const ImuSample& held = gap.imu[faults.faults[0].row];
  double dw = 0.0, df = 0.0;
  for (const ImuSample& s : ref.imu)
    if (in_gap(s)) {
      dw = std::max(dw, (s.w_b - held.w_b).norm());
      df = std::max(df, (s.f_b - held.f_b).norm());
    }
  const double g = 9.82, T = 4.01, tau = 207.0 - 204.01;
  const double dth = dw * T, dv = df * T + g * dw * T * T / 2.0,
               dp = df * T * T / 2.0 + g * dw * T * T * T / 6.0;
  const double bound = dp + dv * tau + g * dth * tau * tau / 2.0;
  std::printf("[figure] gap 4 s: held-row misses %.4f rad/s, %.3f m/s^2; bound %.2f m at 207 s\n",
              dw, df, bound);

  for (const char* name : {"eskf", "rts", "window", "batch"}) {
    const auto est = MakeEstimator(name);
    const Trajectory a = est->Run(ref), b = est->Run(gap);
    const eval::ErrorSeries ea = eval::ComputeErrors(a, ref), eb = eval::ComputeErrors(b, gap);
    ASSERT_EQ(ea.epochs.size(), eb.epochs.size()) << name;
    if (std::string(name) == "eskf") {
      // The first fix after the gap: the innovations differ by the estimate's extra error.
      const auto first = [&](const Trajectory& t) {
        for (const Innovation& in : t.innovations)
          if (in.kind == "gnss_position" && Seconds(ref, in.t) > 206.5) return in;
        return Innovation{};
      };
      const Innovation ia = first(a), ib = first(b);
      ASSERT_NEAR(Seconds(ref, ib.t), 207.0, 1e-6);
      const double extra = (ib.y - ia.y).norm();
      std::printf(
          "[figure] eskf: extra error %.2f m at the first fix (bound %.2f), NIS %.2f "
          "(no gap %.2f)\n",
          extra, bound, ib.nis, ia.nis);
      EXPECT_LE(extra, bound);
      EXPECT_FALSE(ib.rejected);
      EXPECT_LT(ib.nis, 16.27);  // inside the gate: the covariance grew for the whole gap
    }
    // A minute later: back on the no-gap result.
    for (std::size_t k = 0; k < ea.epochs.size(); ++k) {
      if (std::abs(Seconds(ref, ea.epochs[k].t) - 270.0) > 1e-6) continue;
      std::printf("[figure] %s at 270 s: horizontal %.3f m (no gap %.3f m)\n", name,
                  eb.epochs[k].horizontal, ea.epochs[k].horizontal);
      EXPECT_LT(std::abs(eb.epochs[k].horizontal - ea.epochs[k].horizontal),
                0.2 + 0.2 * ea.epochs[k].horizontal)
          << name;
    }
  }
}

}  // namespace
}  // namespace seanav
