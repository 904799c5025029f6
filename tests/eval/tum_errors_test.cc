// evo without alignment on our TUM files (core/tum.h) scores what our evaluation scores: on a
// simulated run, the distance between the estimate's and the truth's TUM positions at each epoch
// equals the norm of eval's position error there, read back from the files seanav-run writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "seanav/core/tum.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

TEST(TumFiles, DistancesToTheTruthAreTheEvaluationsErrors) {
  const sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml");
  sim::SimulationOptions so;
  so.seed = 1;
  const Dataset d = sim::Simulate(sc, so);
  const Trajectory t = MakeEstimator("eskf")->Run(d);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("seanav_tum_errors_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const earth::Geodetic& origin = d.info.initial.pos;
  WriteTumFile((dir / "estimate.tum").string(), TumPoses(t.epochs), origin, "IMU", "eskf");
  WriteTumFile((dir / "truth.tum").string(), TumPoses(d.truth), origin, "IMU", "truth");
  const std::vector<TumRow> est = ReadTumFile((dir / "estimate.tum").string());
  std::map<double, Eigen::Vector3d> truth;
  for (const TumRow& r : ReadTumFile((dir / "truth.tum").string())) truth[r.t] = r.p;
  std::filesystem::remove_all(dir);

  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  ASSERT_EQ(est.size(), e.epochs.size());
  double worst = 0.0, largest = 0.0;
  std::size_t compared = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const auto it = truth.find(est[k].t);  // the truth rows include every epoch time
    if (it == truth.end() || e.epochs[k].interpolated) continue;
    worst = std::max(worst, std::abs((est[k].p - it->second).norm() - e.epochs[k].dp_n.norm()));
    largest = std::max(largest, e.epochs[k].dp_n.norm());
    ++compared;
  }
  EXPECT_GT(compared, est.size() * 9 / 10);
  EXPECT_GT(largest, 0.5);  // errors of a real size, so the check means something
  EXPECT_LT(worst, 1e-6) << "m, over " << compared << " epochs";
}

}  // namespace
}  // namespace seanav
