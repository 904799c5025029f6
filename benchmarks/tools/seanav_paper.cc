// seanav-paper: the paper's two manoeuvres, INS alone, GPS alone and INS+GPS, as a table and
// the paper's figure for each (docs/estimators.md, "The paper, reproduced").
#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app_common.h"
#include "seanav/core/trajectory_io.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace seanav;
using namespace seanav::sim;

int main(int argc, char** argv) {
  std::string out, grade, model;
  std::uint64_t seed = 0;
  po::options_description opts(
      "seanav-paper: the paper's two manoeuvres (paper_straight, paper_turn) with ins, gnss,\n"
      "paper_ekf, eskf and rts on identical simulated data: error table and figures\n\n"
      "Usage: seanav-paper [--out DIR] [--seed N] [--imu-grade G] [--model "
      "matched|realistic|calibration]\n"
      "                    [--no-plots]\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "out,o", po::value(&out)->default_value("paper"),
      "output folder (data sets, estimates, PNG figures)")(
      "seed", po::value(&seed)->default_value(0), "simulation seed (run index)")(
      "imu-grade", po::value(&grade)->default_value("industrial"), "IMU grade of the simulation")(
      "model", po::value(&model)->default_value("matched"),
      "sensor errors: matched (the estimators' model), realistic (the paper's error model) or "
      "calibration (matched plus the terms of the estimators' calibration states)")(
      "no-plots", "do not draw the figures");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-paper", argc, argv, opts, &vm); rc >= 0)
    return rc;
  const char* estimators[] = {"ins", "gnss", "paper_ekf", "eskf", "rts"};
  int status = 0;
  try {
    for (const char* scenario : {"paper_straight", "paper_turn"}) {
      const Scenario sc = LoadScenario(FindScenario(scenario, app::DataDirs("scenarios")));
      SimulationOptions so;
      so.imu_grade = grade;
      so.model = model;
      so.seed = seed;
      so.truth_rate_hz = 0.0;  // truth at every IMU row: the figure's true track is exact
      const Dataset d = Simulate(sc, so);
      const std::string dir = (fs::path(out) / scenario).string();
      WriteDataset(d, dir + "/dataset");
      std::printf("== %s: %s\n", scenario, sc.description.c_str());
      std::printf(
          "   %s IMU, %s errors (seed %llu), GPS sigma %.1f/%.1f/%.1f m at %.0f Hz, %zu fixes\n\n",
          grade.c_str(), model.c_str(), static_cast<unsigned long long>(seed), sc.gnss.sigma_pos(0),
          sc.gnss.sigma_pos(1), sc.gnss.sigma_pos(2), sc.gnss.rate_hz, d.gnss.size());
      std::vector<eval::Summary> rows;
      double gps_rms = 0, final_ins = 0;
      for (const char* name : estimators) {
        const Trajectory t = MakeEstimator(name)->Run(d);
        const eval::ErrorSeries e = eval::ComputeErrors(t, d);
        fs::create_directories(dir + "/" + name);
        WriteEstimateCsv(dir + "/" + name + "/estimate.csv", t);
        eval::WriteErrorCsv(e, dir + "/" + name + "/errors.csv");
        rows.push_back(eval::Summarize(e));
        if (std::string(name) == "gnss") gps_rms = rows.back().horizontal.rms;
        if (std::string(name) == "ins") final_ins = e.epochs.back().horizontal;
      }
      eval::PrintSummaryTable(std::cout, rows);
      std::printf(
          "\n   INS alone ends %.1f m off after %.0f s; horizontal RMS relative to GPS alone:",
          final_ins, NsToSeconds(d.imu.back().t - d.info.initial.t));
      for (const auto& r : rows)
        if (r.estimator != "gnss" && r.estimator != "ins")
          std::printf(" %s %.2f", r.estimator.c_str(), r.horizontal.rms / gps_rms);
      std::printf("\n\n");
      if (!vm.count("no-plots") &&
          !app::RunPlotScript("seanav-paper", "plot_paper.py", dir, "The table above stands."))
        status = 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "seanav-paper: " << e.what() << "\n";
    return 1;
  }
  return status;
}
