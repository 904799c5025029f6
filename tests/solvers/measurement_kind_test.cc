// A measurement kind defined in this file alone, a depth sensor, run through everything a kind
// passes through: registration (one line), the simulator's entry, the data set's files, the
// filter's generic update, innovations.csv and the NIS metrics. No library file knows it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "seanav/core/csv.h"
#include "seanav/core/dataset.h"
#include "seanav/core/earth.h"
#include "seanav/core/measurement.h"
#include "seanav/core/trajectory_io.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

namespace fs = std::filesystem;

// Depth of the IMU below the ellipsoid (m): -h, from the ECEF position (or the flat plane's down
// coordinate). One templated h(x): the filter differentiates it with seanav::Dual.
struct Depth : MeasurementFunctor<1> {
  template <typename T>
  Eigen::Matrix<T, 1, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    if (c.flat) return Eigen::Matrix<T, 1, 1>(x.p_w(2));
    return Eigen::Matrix<T, 1, 1>(-earth::EcefToGeodetic<T>(x.p_w).h);
  }
};

// The one registration line (in a program it would sit in main()): the dimension and the model
// come from the functor's type, the name and the component names are written once.
const bool kDepthRegistered = [] {
  RegisterMeasurementKind<Depth>("depth", "depth of the IMU below the ellipsoid (m)", {"depth_m"});
  return true;
}();

// A kind with a parameter: the depth of a point offset_m (m, in b) from the IMU.
struct OffsetDepth : MeasurementFunctor<1> {
  Eigen::Vector3d l_b = Eigen::Vector3d::Zero();
  template <typename T>
  Eigen::Matrix<T, 1, 1> Predict(const StateView<T>& x, const MeasurementContext&) const {
    return Eigen::Matrix<T, 1, 1>(x.p_w(2) + (x.R_wb * l_b.cast<T>())(2));
  }
};

TEST(MeasurementKind, AKindFromItsFunctorTypeChecksItsComponentsAndParameters) {
  EXPECT_THROW(
      (void)MeasurementKindOf<Depth>("d2", "two names for one component", {"depth_m", "extra_m"}),
      std::invalid_argument);
  // Without a parameter maker the kind takes none, and says so by name.
  const MeasurementKindInfo plain = MeasurementKindOf<Depth>("d1", "plain", {"depth_m"});
  EXPECT_EQ(plain.dim, 1);
  try {
    (void)plain.make({{"offset_m", {0, 0, 1}}});
    ADD_FAILURE() << "a parameter was taken by a kind with none";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'offset_m'"), std::string::npos)
        << e.what();
  }
  const MeasurementKindInfo with = MeasurementKindOf<OffsetDepth>(
      "d3", "with an offset", {"depth_m"}, [](const MeasurementParams& p) {
        CheckParameterNames("d3", p, {"offset_m"});
        OffsetDepth f;
        if (const auto it = p.find("offset_m"); it != p.end())
          f.l_b = Eigen::Vector3d(it->second[0], it->second[1], it->second[2]);
        return f;
      });
  EXPECT_THROW((void)with.make({{"ofset_m", {0, 0, 1}}}), std::invalid_argument);
  const std::unique_ptr<MeasurementModel> m = with.make({{"offset_m", {0, 0, 1.5}}});
  ImuState s;
  s.p_w = Eigen::Vector3d(1, 2, 3);
  const MeasurementContext c;
  EXPECT_DOUBLE_EQ(m->Predict(s, c)(0), 4.5);  // 3 m down, the point 1.5 m below the IMU
  EXPECT_EQ(m->kind(), "d3");
  EXPECT_EQ(m->components(), std::vector<std::string>{"depth_m"});
}

std::string TempDir(const std::string& name) {
  return (fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))).string();
}

sim::Scenario HarbourWithDepth() {
  sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml");
  sim::SimulatedSeries depth;
  depth.kind = "depth";
  depth.rate_hz = 1.0;
  depth.time_offset = 0.5;  // between the GNSS fixes: epochs of their own
  depth.sigma = {0.05};
  sc.measurements.push_back(depth);
  return sc;
}

TEST(MeasurementKind, ADepthSensorDefinedInTheTestRunsThroughFilterFilesAndNis) {
  ASSERT_TRUE(kDepthRegistered);
  sim::SimulationOptions so;
  so.seed = 3;
  const Dataset simulated = sim::Simulate(HarbourWithDepth(), so);
  ASSERT_EQ(simulated.series.size(), 1u);
  const std::size_t rows = simulated.series[0].rows.size();
  EXPECT_GT(rows, 800u);  // 847 s at 1 Hz

  // The data set's files: a depth.csv with the kind's columns, read back exactly.
  const std::string dir = TempDir("seanav_kind_test");
  WriteDataset(simulated, dir);
  {
    std::ifstream f(dir + "/depth.csv");
    std::string header;
    std::getline(f, header);
    EXPECT_EQ(header, "t_s,depth_m,sigma_depth_m");
  }
  const Dataset d = ReadDataset(dir);
  ASSERT_EQ(d.series.size(), 1u);
  ASSERT_EQ(d.series[0].rows.size(), rows);
  EXPECT_EQ(d.series[0].rows[10].z(0), simulated.series[0].rows[10].z(0));
  EXPECT_EQ(d.series[0].rows[10].R(0, 0), simulated.series[0].rows[10].R(0, 0));

  // The filter's generic update takes every depth row, at its own time.
  const Trajectory t = MakeEstimator("eskf")->Run(d);
  std::size_t n_depth = 0;
  for (const Innovation& in : t.innovations) {
    if (in.kind != "depth") continue;
    ++n_depth;
    EXPECT_EQ(in.y.size(), 1);
    EXPECT_EQ(in.t % kNsPerSecond, kNsPerSecond / 2);  // the half seconds
  }
  EXPECT_EQ(n_depth, rows);
  // Epochs at the GNSS fixes and at the depth rows.
  EXPECT_EQ(t.epochs.size(), 1 + d.gnss.size() + rows);

  // innovations.csv labels the rows with the kind's component.
  WriteInnovationsCsv(dir + "/innovations.csv", t);
  // The strict reader accepts it (header, numbers), and one row per depth update carries the
  // kind and its component.
  CsvReader r(dir + "/innovations.csv",
              {"t_s", "kind", "component", "y", "sigma", "nis", "rejected"});
  std::size_t csv_rows = 0;
  while (r.Next()) {
    (void)r.Number(3);
    EXPECT_GT(r.Number(4), 0.0);
    EXPECT_GE(r.Number(5), 0.0);
    ++csv_rows;
  }
  EXPECT_EQ(csv_rows, 3 * (t.innovations.size() - n_depth) + n_depth);
  std::size_t csv_depth = 0;
  {
    std::ifstream f(dir + "/innovations.csv");
    std::string line;
    while (std::getline(f, line)) csv_depth += line.find(",depth,depth_m,") != std::string::npos;
  }
  EXPECT_EQ(csv_depth, rows);
  fs::remove_all(dir);

  // NIS of the new kind with its own dof: a consistent filter on model-matched data gives a mean
  // NIS inside the 99.9% interval of the average of n chi-square(1) values.
  const eval::NisResult nis = eval::ComputeNis(t.innovations);
  const eval::NisKindResult* k = nis.Find("depth");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->dof, 1);
  EXPECT_EQ(k->count + k->rejected, rows);
  const eval::Interval avg = eval::ChiSquareAverageBounds(1, static_cast<int>(k->count), 0.999);
  std::printf(
      "[figure] depth kind on harbour (seed 3): %zu updates, mean NIS %.3f (1 expected, "
      "99.9%% interval of the mean [%.3f, %.3f]), %.1f%% inside [%.4f, %.2f], %zu gated\n",
      k->count, k->mean_nis, avg.lo, avg.hi, 100 * k->frac_inside, k->bounds.lo, k->bounds.hi,
      k->rejected);
  EXPECT_TRUE(avg.Contains(k->mean_nis)) << k->mean_nis;
  EXPECT_NEAR(k->frac_inside, 0.95, 0.03);

  // And it does what a depth sensor should: the vertical error falls far below the GNSS-only one.
  Dataset without = d;
  without.series.clear();
  const double down_with = eval::Summarize(eval::ComputeErrors(t, d)).down.rms;
  const double down_without =
      eval::Summarize(eval::ComputeErrors(MakeEstimator("eskf")->Run(without), d)).down.rms;
  std::printf(
      "[figure] depth kind on harbour: down RMS %.3f m with depth (sigma 0.05 m), %.3f m "
      "without\n",
      down_with, down_without);
  EXPECT_LT(down_with, 0.2 * down_without);
  EXPECT_LT(down_with, 0.1);
}

TEST(MeasurementKind, ADataSetWithAnUnregisteredKindIsRefusedWithFileAndLine) {
  ASSERT_TRUE(kDepthRegistered);
  sim::Scenario sc = HarbourWithDepth();
  sc.segments.resize(1);
  const Dataset d = sim::Simulate(sc, sim::SimulationOptions{});
  const std::string dir = TempDir("seanav_kind_unknown");
  WriteDataset(d, dir);
  // Rename the kind in dataset.yaml to one nobody registered.
  std::string yaml;
  {
    std::ifstream f(dir + "/dataset.yaml");
    yaml.assign(std::istreambuf_iterator<char>(f), {});
  }
  const std::size_t at = yaml.find("kind: depth");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 11, "kind: sonar");
  std::ofstream(dir + "/dataset.yaml") << yaml;
  try {
    (void)ReadDataset(dir);
    ADD_FAILURE() << "an unknown kind was accepted";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dataset.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown measurement kind 'sonar'"), std::string::npos) << what;
    EXPECT_NE(what.find("depth"), std::string::npos) << what;  // lists the registered ones
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seanav
