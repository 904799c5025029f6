// seanav-simulate: a scenario, an IMU grade and a seed make a data set (docs/dataset_format.md).
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include "app_common.h"
#include "seanav/core/dataset.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"

namespace po = boost::program_options;
using namespace seanav;
using namespace seanav::sim;

int main(int argc, char** argv) {
  std::string scenario_arg, grade, out, model;
  std::uint64_t seed = 0;
  double truth_rate = 10.0;
  std::string grades;
  for (const auto& g : ImuGradeNames()) grades += (grades.empty() ? "" : ", ") + g;
  po::options_description opts(
      "seanav-simulate: simulate a voyage's IMU, GNSS and truth into a data set folder\n\n"
      "Usage: seanav-simulate --scenario NAME|FILE --out DIR [--imu-grade G] [--seed N]\n"
      "                       [--model matched|realistic|calibration] [--truth-rate HZ] "
      "[--quiet]\n\n"
      "NAME is looked up as data/scenarios/NAME.yaml (see --list). The same scenario, grade and\n"
      "seed give the same files on every machine.\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "list", "list the scenarios found")("scenario", po::value(&scenario_arg),
                                          "scenario name or YAML file (docs/voyages.md)")(
      "out", po::value(&out),
      "output folder (created; dataset.yaml and CSV files are overwritten)")(
      "imu-grade", po::value(&grade)->default_value("industrial"),
      ("IMU grade: " + grades).c_str())(
      "seed", po::value(&seed)->default_value(0),
      "run index; with the scenario name it seeds every random stream")(
      "model", po::value(&model)->default_value("matched"),
      "sensor errors: matched (exactly the estimators' model), realistic (the paper's error "
      "model, GNSS errors) or calibration (matched plus the scale, cross-axis and "
      "g-sensitivity terms the estimators' calibration states model; docs/sensors.md)")(
      "truth-rate", po::value(&truth_rate)->default_value(10.0),
      "truth.csv rate (Hz), dividing the IMU rate; 0 = IMU rate")(
      "no-initial-error",
      "start the initial estimate at the truth (default: perturbed by its sigmas)")(
      "quiet,q", "no progress on stderr");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-simulate", argc, argv, opts, &vm); rc >= 0)
    return rc;
  const std::vector<std::string> dirs = app::DataDirs("scenarios");
  if (vm.count("list")) {
    // Every *.yaml in the data directories; a name found earlier in the search order wins.
    std::set<std::string> seen;
    for (const std::string& d : dirs) {
      std::error_code ec;
      std::vector<std::string> files;
      for (const auto& e : std::filesystem::directory_iterator(d, ec))
        if (e.path().extension() == ".yaml") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const std::string& p : files) {
        try {
          const Scenario s = LoadScenario(p);
          if (seen.insert(s.name).second)
            std::printf("%-16s %6.0f s  %-6s %s\n", s.name.c_str(), s.MakeVoyage().duration(),
                        s.earth.flat_earth ? "flat" : "wgs84", p.c_str());
        } catch (const ScenarioError& e) {
          std::fprintf(stderr, "seanav-simulate: skipping %s\n", e.what());
        }
      }
    }
    return 0;
  }
  if (scenario_arg.empty() || out.empty()) {
    std::cerr << "seanav-simulate: --scenario and --out are required (see --help)\n";
    return 2;
  }
  try {
    const Scenario sc = LoadScenario(FindScenario(scenario_arg, dirs));
    SimulationOptions so;
    so.imu_grade = grade;
    so.model = model;
    so.seed = seed;
    so.truth_rate_hz = truth_rate;
    so.perturb_initial = !vm.count("no-initial-error");
    const bool quiet = vm.count("quiet") > 0;
    int last = -1;
    if (!quiet)
      so.progress = [&](double f) {
        const int pct = static_cast<int>(f * 100.0);
        if (pct / 10 != last / 10)
          std::fprintf(stderr, "\rsimulating %s: %3d%%", sc.name.c_str(), pct);
        last = pct;
      };
    const Dataset d = Simulate(sc, so);
    if (!quiet)
      std::fprintf(stderr, "\rsimulating %s: done   \nwriting %s\n", sc.name.c_str(), out.c_str());
    WriteDataset(d, out);

    // Summary from the written truth and the voyage.
    const EarthModel earth(d.info.earth);
    double distance = 0.0, max_speed = 0.0;
    for (std::size_t i = 1; i < d.truth.size(); ++i) {
      distance += earth::NedDifference(d.truth[i].pos, d.truth[i - 1].pos).head<2>().norm();
      max_speed = std::max(max_speed, d.truth[i].v_n.head<2>().norm());
    }
    const Voyage v = sc.MakeVoyage();
    std::printf("data set       %s (%s)\n", out.c_str(), d.info.name.c_str());
    std::printf("scenario       %s (%s Earth), %zu segments\n", sc.name.c_str(),
                sc.earth.flat_earth ? "flat" : "WGS-84", sc.segments.size());
    std::printf("duration       %.1f s (%.1f min)\n", v.duration(), v.duration() / 60.0);
    std::printf("distance       %.1f m over ground, max speed %.2f m/s\n", distance, max_speed);
    std::printf("max turn rate  %.2f deg/s\n", v.max_yaw_rate() * earth::kRadToDeg);
    std::printf("IMU            %zu rows at %.0f Hz, grade %s, model %s, seed %llu\n", d.imu.size(),
                d.info.imu_rate_hz, d.info.imu_grade.c_str(), d.info.model.c_str(),
                static_cast<unsigned long long>(seed));
    std::printf("GNSS           %zu fixes at %.2f Hz, position%s, lever arm [%.2f %.2f %.2f] m\n",
                d.gnss.size(), d.info.gnss.rate_hz,
                d.info.gnss.velocity ? " and velocity" : " only", d.info.gnss.lever_arm_b(0),
                d.info.gnss.lever_arm_b(1), d.info.gnss.lever_arm_b(2));
    std::printf("truth          %zu rows at %.1f Hz\n", d.truth.size(), d.info.truth_rate_hz);
    for (const MeasurementSeries& m : d.series)
      std::printf("measurements   %s: %zu rows (%s.csv)\n", m.kind.c_str(), m.rows.size(),
                  m.kind.c_str());
    if (!sc.excites.empty()) std::printf("excites        %s\n", sc.excites.c_str());
  } catch (const std::exception& e) {
    std::cerr << "seanav-simulate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
