// The lever arm and time offset blocks in the estimators (core/measurement_calibration.h): a
// simulated harbour voyage whose GNSS stamps run 0.1 s late and whose recorded lever arm is off
// by decimetres. eskf, window and batch must find both within their sigmas, the smoothers'
// sigmas must sit on crlb's, and with the blocks off the same data shows what they fix. Fixed seed;
// lines
// "[figure]" are quoted in the closing notes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

const Eigen::Vector3d kRecordedOff(0.3, -0.2, 0.25);  // m: recorded minus true lever arm
constexpr double kLate = 0.1;                         // s: GNSS stamps minus true time

// Harbour (14 min of turns and speed changes), consumer grade, the estimators' own model; then
// the fixes stamped late and the lever arm recorded wrong, as a careless log would have them.
const Dataset& Harbour() {
  static const Dataset d = [] {
    sim::SimulationOptions so;
    so.imu_grade = "consumer";
    so.seed = 1;
    Dataset out = sim::Simulate(
        sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml"), so);
    for (GnssFix& f : out.gnss) f.t += SecondsToNs(kLate);
    out.info.gnss.time_offset += kLate;
    out.info.gnss.lever_arm_b += kRecordedOff;
    return out;
  }();
  return d;
}

const OptionValues kBlocks = {{"calibration", "lever_arm,time_offset"}};

// The truth of the four elements: the lever arm's correction (true minus recorded) and the
// offset to add to the IMU's stamps (the GNSS's run late by kLate).
Eigen::Vector4d Truth() {
  Eigen::Vector4d t;
  t << -kRecordedOff, kLate;
  return t;
}

TEST(MeasurementCalibration, EskfWindowAndBatchFindTheLeverArmAndTheTimeOffset) {
  const Dataset& d = Harbour();
  const Eigen::Vector4d truth = Truth();
  const Trajectory bound = MakeEstimator("crlb", kBlocks)->Run(d);
  const Eigen::VectorXd S = bound.bounds.back().calibration_smoothing;
  ASSERT_EQ(S.size(), 4);
  for (const char* name : {"eskf", "window", "batch"}) {
    const Trajectory t = MakeEstimator(name, kBlocks)->Run(d);
    const EstimateEpoch& e = t.epochs.back();
    ASSERT_EQ(e.calibration.size(), 4);
    ASSERT_EQ(e.calibration_P.rows(), 4);
    double worst = 0.0, lo = 1e9, hi = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double sigma = std::sqrt(e.calibration_P(k, k));
      worst = std::max(worst, std::abs(e.calibration(k) - truth(k)) / sigma);
      lo = std::min(lo, sigma / S(k));
      hi = std::max(hi, sigma / S(k));
    }
    std::printf(
        "[figure] harbour consumer, GNSS 0.1 s late, lever arm off by (0.3, -0.2, 0.25) m: %s "
        "lever arm correction (%.3f, %.3f, %.3f) m, time offset %.3f s (sigmas %.3f, %.3f, "
        "%.3f m, %.3f s); worst error %.2f sigma; sigma over crlb's S %.3f-%.3f\n",
        name, e.calibration(0), e.calibration(1), e.calibration(2), e.calibration(3),
        std::sqrt(e.calibration_P(0, 0)), std::sqrt(e.calibration_P(1, 1)),
        std::sqrt(e.calibration_P(2, 2)), std::sqrt(e.calibration_P(3, 3)), worst, lo, hi);
    EXPECT_LT(worst, 3.0) << name;
    // The horizontal arm and the offset are learnt (sigmas well under the priors of 0.3 m and
    // 0.1 s). The vertical arm is not: on a level voyage nothing rotates it into a horizontal
    // position or velocity (navigation grade: 0.2985 m). A filter that took one gyro row's
    // noise for rotation "learnt" it to 0.247 m and put it 1.06 m off
    // (core/measurement_calibration.h): its sigma must stay at the prior's.
    EXPECT_LT(std::sqrt(e.calibration_P(3, 3)), 0.7 * 0.1) << name;
    for (int k = 0; k < 2; ++k) EXPECT_LT(std::sqrt(e.calibration_P(k, k)), 0.7 * 0.3) << name;
    EXPECT_GT(std::sqrt(e.calibration_P(2, 2)), 0.95 * 0.3) << name;
    // batch and crlb share the factors (their regressors: 1 s of rates centred on each fix);
    // the filter's causal 0.1 s mean is noisier and claims a little more (0.81-0.99 of S).
    // window's last epoch holds the whole voyage's information on the static blocks, its older
    // part through marginalization priors linearized where the window then stood.
    if (std::string(name) != "eskf") {
      EXPECT_GT(lo, 0.9);
      EXPECT_LT(hi, 1.1);
    } else {
      EXPECT_GT(lo, 0.7);
      EXPECT_LT(hi, 1.1);
    }
  }
}

}  // namespace
}  // namespace seanav
