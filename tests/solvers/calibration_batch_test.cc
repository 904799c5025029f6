// batch and window with static calibration blocks: against rts on the same data (the same problem,
// solved by a filter and a smoother: their posterior sigmas of each term must agree), against the
// simulator's drawn terms and against crlb's augmented bound, and the options it refuses. Fixed
// seed; lines "[figure]" are quoted in the closing notes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "seanav/sim/provenance.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"
#include "seanav/solvers/smoother.h"

namespace seanav {
namespace {

// The harbour voyage (14 min: moored, manoeuvring, transit) at consumer grade, with the
// calibration terms drawn (model calibration). Its rest windows' zero-rate updates are off: they
// do not model the gyro terms yet.
const Dataset& Harbour() {
  static const Dataset d = [] {
    sim::SimulationOptions so;
    so.imu_grade = "consumer";
    so.model = "calibration";
    so.seed = 1;
    return sim::Simulate(
        sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml"), so);
  }();
  return d;
}

const OptionValues kCalibration = {{"calibration", "imu"}, {"zero_angular_rate", "false"}};

const Trajectory& BatchRun() {
  static const Trajectory t = MakeEstimator("batch", kCalibration)->Run(Harbour());
  return t;
}

TEST(CalibrationBatch, AgreesWithRtsAndTheBoundAndRecoversTheDrawnTerms) {
  const Dataset& d = Harbour();
  const Trajectory& batch = BatchRun();
  const Trajectory rts = MakeEstimator("rts", kCalibration)->Run(d);
  ASSERT_EQ(batch.layout, rts.layout);
  const EstimateEpoch& b = batch.epochs.back();
  const EstimateEpoch& r = rts.epochs.back();
  const Eigen::VectorXd truth =
      sim::DrawnCalibration(sim::ReadProvenance(d.info).drawn, batch.layout);
  ASSERT_EQ(b.calibration.size(), truth.size());
  ASSERT_EQ(r.calibration.size(), truth.size());
  // The covariances are read below at (k, k): square, of the calibration's size (a batch that
  // returned only the state's 15 would fail here rather than read outside).
  ASSERT_EQ(b.calibration_P.rows(), truth.size());
  ASSERT_EQ(b.calibration_P.cols(), truth.size());
  ASSERT_EQ(r.calibration_P.rows(), truth.size());
  ASSERT_EQ(r.calibration_P.cols(), truth.size());
  // Every epoch carries the one static estimate.
  EXPECT_EQ(batch.epochs.front().calibration, b.calibration);
  double lo = 1e9, hi = 0.0, apart = 0.0, sum = 0.0, worst = 0.0;
  for (Eigen::Index k = 0; k < truth.size(); ++k) {
    const double sb = std::sqrt(b.calibration_P(k, k)), sr = std::sqrt(r.calibration_P(k, k));
    lo = std::min(lo, sb / sr);
    hi = std::max(hi, sb / sr);
    apart = std::max(apart, std::abs(b.calibration(k) - r.calibration(k)) / sb);
    const double z = (truth(k) - b.calibration(k)) / sb;
    sum += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double rms = std::sqrt(sum / double(truth.size()));
  std::printf(
      "[figure] harbour consumer, 27 IMU terms: batch/rts sigma %.3f-%.3f, estimates %.2f "
      "sigma apart at most; batch error/sigma RMS %.2f, worst %.2f\n",
      lo, hi, apart, rms, worst);
  // The same information: the sigmas within the two linearizations' difference.
  EXPECT_GT(lo, 0.85);
  EXPECT_LT(hi, 1.2);
  EXPECT_LT(apart, 0.5);
  // Some terms are learnt (else agreement would be the prior's, proving little): the posterior
  // below 60% of the prior for at least one.
  const Eigen::VectorXd prior = CalibrationPrior(batch.layout, d.info.imu_unmodelled, {});
  double best = 1.0;
  for (Eigen::Index k = 0; k < truth.size(); ++k)
    best = std::min(best, std::sqrt(b.calibration_P(k, k)) / prior(k));
  EXPECT_LT(best, 0.6);
  EXPECT_LT(rms, 1.5);
  EXPECT_GT(rms, 0.5);  // sigmas not inflated either
  EXPECT_LT(worst, 4.0);

  // crlb with the blocks: the information of the same factors at the truth (the calibration's
  // Jacobians at zero), so batch's posterior sigmas at its solution sit next to the bound's S;
  // each bound below the prior, S below L below F, F at the last epoch equal to S.
  const Trajectory bound = MakeEstimator("crlb", kCalibration)->Run(d);
  ASSERT_EQ(bound.layout, batch.layout);
  const BoundEpoch& last = bound.bounds.back();
  const Eigen::Index nc = prior.size();
  ASSERT_EQ(last.calibration_smoothing.size(), nc);
  double blo = 1e9, bhi = 0.0;
  for (Eigen::Index k = 0; k < nc; ++k) {
    const double sb = std::sqrt(batch.epochs.back().calibration_P(k, k));
    blo = std::min(blo, sb / last.calibration_smoothing(k));
    bhi = std::max(bhi, sb / last.calibration_smoothing(k));
    EXPECT_LE(last.calibration_smoothing(k), prior(k) * (1 + 1e-9));
    EXPECT_NEAR(last.calibration_filtering(k), last.calibration_smoothing(k),
                1e-6 * last.calibration_smoothing(k));
    // Earlier, the filtering bound knows less than the smoothing bound.
    const BoundEpoch& mid = bound.bounds[bound.bounds.size() / 2];
    EXPECT_GE(mid.calibration_filtering(k), mid.calibration_smoothing(k) * (1 - 1e-9));
    EXPECT_GE(mid.calibration_lag(k), mid.calibration_smoothing(k) * (1 - 1e-9));
    EXPECT_LE(mid.calibration_lag(k), mid.calibration_filtering(k) * (1 + 1e-9));
  }
  std::printf(
      "[figure] harbour consumer: batch's calibration sigmas over the augmented bound's "
      "S: %.3f-%.3f\n",
      blo, bhi);
  EXPECT_GT(blo, 0.9);
  EXPECT_LT(bhi, 1.1);
}

// window with the same blocks: static over the window, marginalized with the states. Its last
// epoch holds the voyage's information on them (older parts through marginalization priors), so
// its sigmas sit on batch's; online, the sigmas it claims at each epoch are those of the
// information so far: between batch's and the prior, and non-increasing (a random constant only
// gains information); its lagged sigmas at most its online ones at the same epoch.
TEST(CalibrationBatch, WindowEstimatesTheBlocksAsBatchDoes) {
  const Dataset& d = Harbour();
  const Trajectory& batch = BatchRun();
  const Trajectory w = MakeEstimator("window", kCalibration)->Run(d);
  ASSERT_EQ(w.layout, batch.layout);
  ASSERT_FALSE(w.epochs.empty());
  ASSERT_FALSE(w.online.empty());
  const EstimateEpoch& b = batch.epochs.back();
  const EstimateEpoch& e = w.epochs.back();
  const Eigen::VectorXd truth =
      sim::DrawnCalibration(sim::ReadProvenance(d.info).drawn, batch.layout);
  const Eigen::Index nc = truth.size();
  ASSERT_EQ(e.calibration.size(), nc);
  ASSERT_EQ(e.calibration_P.rows(), nc);
  ASSERT_EQ(e.calibration_P.cols(), nc);
  const Eigen::VectorXd prior = CalibrationPrior(batch.layout, d.info.imu_unmodelled, {});
  double lo = 1e9, hi = 0.0, apart = 0.0, sum = 0.0, worst = 0.0;
  for (Eigen::Index k = 0; k < nc; ++k) {
    const double sw = std::sqrt(e.calibration_P(k, k)), sb = std::sqrt(b.calibration_P(k, k));
    lo = std::min(lo, sw / sb);
    hi = std::max(hi, sw / sb);
    apart = std::max(apart, std::abs(e.calibration(k) - b.calibration(k)) / sb);
    const double z = (truth(k) - e.calibration(k)) / sw;
    sum += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double rms = std::sqrt(sum / double(nc));
  // Online: non-increasing sigmas between batch's and the prior's.
  double rise = 0.0, below = 1e9, above = 0.0;
  for (std::size_t i = 1; i < w.online.size(); ++i) {
    ASSERT_EQ(w.online[i].calibration_P.rows(), nc);
    for (Eigen::Index k = 0; k < nc; ++k) {
      const double s = std::sqrt(w.online[i].calibration_P(k, k));
      rise = std::max(rise, s / std::sqrt(w.online[i - 1].calibration_P(k, k)) - 1.0);
      below = std::min(below, s / std::sqrt(b.calibration_P(k, k)));
      above = std::max(above, s / prior(k));
    }
  }
  // Lagged at most online at the same epoch (it has seen the window's later fixes).
  std::size_t j = 0, compared = 0;
  double lag_above = 0.0;
  for (const EstimateEpoch& l : w.epochs) {
    while (j < w.online.size() && w.online[j].t < l.t) ++j;
    if (j == w.online.size() || w.online[j].t != l.t) continue;
    ++compared;
    for (Eigen::Index k = 0; k < nc; ++k)
      lag_above = std::max(
          lag_above, std::sqrt(l.calibration_P(k, k) / w.online[j].calibration_P(k, k)) - 1.0);
  }
  std::printf(
      "[figure] harbour consumer, 27 IMU terms: window/batch sigma %.3f-%.3f, estimates %.2f "
      "batch sigma apart at most; window error/sigma RMS %.2f, worst %.2f; online sigma: largest "
      "rise %.2e, %.3f-%.3f of batch's to %.3f of the prior; lagged over online at most 1 + "
      "%.2e (%zu epochs)\n",
      lo, hi, apart, rms, worst, rise, below, 1.0, above, lag_above, compared);
  // The terms learnt in the turns (gyro misalignments) end a little more confident than batch's
  // (0.88 and 0.91 of its sigma; the marginalization priors keep the Jacobians of where the
  // window stood, batch re-linearizes the whole voyage) and up to 0.6 of batch's sigma apart.
  // First-estimate Jacobians make it worse here (0.76, 1.19 apart): they hold the states' blocks
  // but not the calibration's.
  EXPECT_GT(lo, 0.85);
  EXPECT_LT(hi, 1.2);
  EXPECT_LT(apart, 1.0);
  EXPECT_LT(rms, 1.5);
  EXPECT_GT(rms, 0.5);
  EXPECT_LT(worst, 4.0);
  // Re-linearization moves the online sigmas a little (0.9% at most), never up by more.
  EXPECT_LT(rise, 1e-2);
  EXPECT_LT(above, 1.0 + 1e-9);
  EXPECT_GT(below, 0.85);
  EXPECT_GT(compared, w.epochs.size() / 2);
  EXPECT_LT(lag_above, 1e-2);
}

TEST(CalibrationBatch, RefusesWhatItDoesNotEstimate) {
  EXPECT_NO_THROW(MakeEstimator("window", {{"calibration", "gyro_scale"}}));
  EXPECT_NO_THROW(MakeEstimator("crlb", {{"calibration", "gyro_scale"}}));
  EXPECT_NO_THROW(MakeEstimator("window", {{"calibration", "lever_arm"}}));
  EXPECT_NO_THROW(MakeEstimator("batch", {{"calibration", "lever_arm,time_offset"}}));
  // The smoothers' blocks are random constants.
  for (const char* name : {"batch", "window"})
    EXPECT_THROW(MakeEstimator(name, {{"calibration", "gyro_scale"}, {"calibration_tau", "600"}}),
                 std::invalid_argument)
        << name;
  EXPECT_NO_THROW(MakeEstimator("batch", {{"calibration", "imu"}}));
  // The zero-rate updates at rest do not model the gyro terms: refused with what to do.
  try {
    MakeEstimator("batch", {{"calibration", "gyro_g_sensitivity"}})->Run(Harbour());
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zero_angular_rate=false"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace seanav
