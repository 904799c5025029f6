// The filters' acceptance checks (issue 6) with fixed seeds: the paper's claim on its two
// manoeuvres, and consistency of eskf and rts over 50 model-matched coastal runs. Lines
// "[figure]" are quoted in the closing notes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

using namespace seanav::sim;

Scenario Load(const std::string& name) {
  return LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml");
}

class PaperScenario : public ::testing::TestWithParam<const char*> {};

// Industrial IMU, 2.5 m GPS: INS alone drifts; paper_ekf and eskf at most 0.6 of the GPS RMS;
// rts below eskf.
TEST_P(PaperScenario, InsDriftsIntegrationBeatsGpsSmootherBeatsFilter) {
  const Scenario sc = Load(GetParam());
  SimulationOptions so;
  so.seed = 0;
  const Dataset d = Simulate(sc, so);
  auto h_rms = [&](const char* name, double* final_error = nullptr) {
    const eval::ErrorSeries e = eval::ComputeErrors(MakeEstimator(name)->Run(d), d);
    if (final_error) *final_error = e.epochs.back().horizontal;
    return eval::Summarize(e).horizontal.rms;
  };
  double ins_final;
  const double ins = h_rms("ins", &ins_final), gps = h_rms("gnss"), paper = h_rms("paper_ekf"),
               eskf = h_rms("eskf"), rts = h_rms("rts");
  std::printf(
      "[figure] %s seed 0 horizontal RMS: ins %.1f (final %.1f), gnss %.3f, paper_ekf %.3f (%.2f "
      "of gnss), "
      "eskf %.3f (%.2f), rts %.3f m\n",
      GetParam(), ins, ins_final, gps, paper, paper / gps, eskf, eskf / gps, rts);
  EXPECT_GT(ins_final, 10.0 * gps);  // INS alone drifts
  EXPECT_LE(paper, 0.6 * gps);
  EXPECT_LE(eskf, 0.6 * gps);
  EXPECT_LT(rts, eskf);
}
INSTANTIATE_TEST_SUITE_P(Filters, PaperScenario, ::testing::Values("paper_straight", "paper_turn"));

// 50 model-matched coastal runs: the average NEES of each 3-dof block inside its 95% bounds
// [2.36, 3.72] for at least 90% of the epochs, and the NIS likewise.
TEST(Consistency, EskfAndRtsOnFiftyCoastalRuns) {
  const Scenario sc = Load("coastal");  // sea state 4: the filters see wave motion
  const VoyageCache cache(sc);          // the voyage once; each run draws only its errors
  const int runs = 50;
  std::vector<eval::ErrorSeries> eskf, rts;
  std::vector<std::vector<Innovation>> innovations;
  for (int r = 0; r < runs; ++r) {
    SimulationOptions so;
    so.seed = static_cast<std::uint64_t>(r);
    so.truth_rate_hz = 1.0;
    const Dataset d = Simulate(cache, so);
    const Trajectory te = MakeEstimator("eskf")->Run(d);
    eskf.push_back(eval::ComputeErrors(te, d));
    innovations.push_back(te.innovations);
    rts.push_back(eval::ComputeErrors(MakeEstimator("rts")->Run(d), d));
  }
  // The gate rejects about 0.1% of the updates, differently in each run: score the NIS of all
  // updates, as the model predicts them.
  eval::NisOptions no;
  no.include_rejected = true;
  const eval::MonteCarloNis nis = eval::AggregateNis(innovations, no);
  ASSERT_NE(nis.Find("gnss_position"), nullptr);
  ASSERT_NE(nis.Find("gnss_velocity"), nullptr);
  const eval::MonteCarloNisKind &pos = *nis.Find("gnss_position"),
                                &vel = *nis.Find("gnss_velocity");
  for (const auto* mc : {&eskf, &rts}) {
    const eval::MonteCarloResult m = eval::AggregateRuns(*mc);
    const char* name = mc == &eskf ? "eskf" : "rts";
    std::printf(
        "[figure] coastal, %d runs, %s: mean NEES pos %.2f vel %.2f att %.2f; epochs inside [%.2f, "
        "%.2f]: "
        "pos %.1f%% vel %.1f%% att %.1f%%\n",
        runs, name, m.pos.overall_mean, m.vel.overall_mean, m.att.overall_mean, m.bounds.lo,
        m.bounds.hi, 100 * m.pos.frac_inside, 100 * m.vel.frac_inside, 100 * m.att.frac_inside);
    EXPECT_NEAR(m.bounds.lo, 2.36, 0.005);
    EXPECT_NEAR(m.bounds.hi, 3.72, 0.005);
    EXPECT_GE(m.pos.frac_inside, 0.9) << name;
    EXPECT_GE(m.vel.frac_inside, 0.9) << name;
    EXPECT_GE(m.att.frac_inside, 0.9) << name;
  }
  std::printf(
      "[figure] coastal, %d runs, eskf NIS: position mean %.2f, %.1f%% inside; velocity mean %.2f, "
      "%.1f%% inside\n",
      runs, pos.overall_mean, 100 * pos.frac_inside, vel.overall_mean, 100 * vel.frac_inside);
  EXPECT_GE(pos.frac_inside, 0.9);
  EXPECT_GE(vel.frac_inside, 0.9);
}

}  // namespace
}  // namespace seanav
