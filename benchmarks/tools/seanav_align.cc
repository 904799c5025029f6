// seanav-align: the alignment figures (docs/alignment.md). Over seeds of a simulated voyage,
// in the matched and realistic sensor models, each alignment method's yaw error at the end of
// a 60 s and a 120 s window, and the ESKF's yaw error at 120 s when it starts from the 60 s
// alignment, against the ESKF started from the data set's known (perturbed) initial state. A
// constant current is added to the GNSS (--current) so that the heading is not the course over
// ground, as at sea.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/so3.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/alignment.h"
#include "seanav/solvers/estimator.h"

namespace po = boost::program_options;
using namespace seanav;

namespace {

constexpr double kAt1 = 60.0, kAt2 = 120.0;  // s after the data start

/// One figure of one run.
struct Row {
  std::string model;
  std::uint64_t seed = 0;
  std::string start;       ///< "wahba", "level_cog" (the alignment itself), "eskf/<start>"
  double at_s = 0.0;       ///< s after the data start
  std::string used;        ///< the method actually used (after a fallback)
  double yaw_err = 0.0;    ///< rad, truth minus estimate, wrapped
  double yaw_sigma = 0.0;  ///< rad, reported (NaN if none)
};

double Yaw(const Eigen::Quaterniond& q) { return so3::EulerFromMatrix(q.toRotationMatrix()).yaw; }

double YawError(const Dataset& d, TimeNs t, const Eigen::Quaterniond& q_est) {
  for (const TruthRecord& r : d.truth)
    if (r.t == t) {
      const double a = Yaw(r.q_nb) - Yaw(q_est);
      return std::atan2(std::sin(a), std::cos(a));
    }
  throw std::runtime_error("no truth record at " + std::to_string(NsToSeconds(t)) + " s");
}

/// The ESKF's yaw error and sigma at time t (an epoch of its trajectory there).
void EskfAt(const Dataset& d, const Trajectory& tr, TimeNs t, Row* row) {
  for (const EstimateEpoch& e : tr.epochs)
    if (e.t == t) {
      row->yaw_err = YawError(d, t, e.q_nb);
      row->yaw_sigma = e.has_covariance ? std::sqrt(e.P(kAtt + 2, kAtt + 2)) : NAN;
      return;
    }
  throw std::runtime_error("eskf: no epoch at " + std::to_string(NsToSeconds(t)) + " s");
}

/// The data set up to `end` (ns): the ESKF needs no more.
Dataset Truncate(const Dataset& d, TimeNs end) {
  Dataset c = d;
  const auto after = [end](const auto& x) { return x.t > end; };
  c.imu.erase(std::remove_if(c.imu.begin(), c.imu.end(), after), c.imu.end());
  c.gnss.erase(std::remove_if(c.gnss.begin(), c.gnss.end(), after), c.gnss.end());
  c.truth.erase(std::remove_if(c.truth.begin(), c.truth.end(), after), c.truth.end());
  for (MeasurementSeries& s : c.series)
    s.rows.erase(std::remove_if(s.rows.begin(), s.rows.end(), after), s.rows.end());
  return c;
}

/// A constant current v_c (m/s, in n) added to the GNSS: ground velocity = water velocity +
/// v_c, so the antenna drifts by v_c t and its velocity carries v_c, while the IMU rows (no
/// acceleration from a constant current) stay as they are. The neglected Coriolis term
/// 2 w_ie x v_c is 7e-5 m/s^2 at 0.5 m/s, below an industrial accelerometer's bias. The heading
/// then differs from the course over ground, as leeway and current make it at sea; the
/// simulator's voyages have neither.
void AddCurrent(const Eigen::Vector3d& v_c, Dataset* d) {
  const EarthModel E(d->info.earth);
  for (GnssFix& f : d->gnss) {
    const double t = NsToSeconds(f.t - d->info.initial.t);
    f.pos = E.ToGeodetic(E.Displace(E.FromGeodetic(f.pos), v_c * t));
    if (f.has_velocity) f.v_n += v_c;
  }
}

struct Stats {
  double mean_abs = 0, se_mean_abs = 0, rms = 0, se_rms = 0, max_abs = 0, mean_sigma = 0;
  std::size_t n = 0;
};

/// Mean |e| and RMS with their standard errors over seeds (the RMS's by the delta method,
/// se(rms) = se(mean e^2) / (2 rms)), in the unit of e.
Stats Summarize(const std::vector<double>& e, const std::vector<double>& sigma) {
  Stats s;
  s.n = e.size();
  if (e.empty()) return s;
  const double n = static_cast<double>(e.size());
  double sa = 0, sa2 = 0, s2 = 0, s4 = 0, ssig = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double a = std::abs(e[i]);
    sa += a;
    sa2 += a * a;
    s2 += a * a;
    s4 += a * a * a * a;
    s.max_abs = std::max(s.max_abs, a);
    ssig += sigma[i];
  }
  s.mean_abs = sa / n;
  s.rms = std::sqrt(s2 / n);
  s.mean_sigma = ssig / n;
  if (e.size() > 1) {
    s.se_mean_abs = std::sqrt(std::max(0.0, (sa2 / n - s.mean_abs * s.mean_abs)) / (n - 1));
    const double m2 = s2 / n, var2 = std::max(0.0, s4 / n - m2 * m2);
    s.se_rms = s.rms > 0 ? std::sqrt(var2 / (n - 1)) / (2.0 * s.rms) : 0.0;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_arg, grade, models_arg, out;
  int seeds = 20;
  std::uint64_t first_seed = 0;
  double current = 0.5, current_toward = 120.0;
  po::options_description opts(
      "seanav-align: yaw error of the alignment methods (docs/alignment.md) 60 s and 120 s after\n"
      "the start of a simulated voyage, over seeds, and of the ESKF started from the 60 s\n"
      "alignment at 120 s, against the ESKF from the data set's known initial state\n\n"
      "Usage: seanav-align [--scenario NAME] [--seeds N] [--out DIR]\n\nOptions");
  opts.add_options()("help,h", "this help")("version", "print the version")(
      "scenario", po::value(&scenario_arg)->default_value("coastal_cold_start"),
      "scenario name (data/scenarios) or file")(
      "grade", po::value(&grade)->default_value("industrial"), "IMU grade")(
      "model", po::value(&models_arg)->default_value("matched,realistic"),
      "sensor models, comma-separated: matched, realistic")(
      "seeds", po::value(&seeds)->default_value(20), "number of seeds")(
      "first-seed", po::value(&first_seed)->default_value(0), "the first seed")(
      "current", po::value(&current)->default_value(0.5),
      "m/s: a constant current added to the GNSS (heading != course over ground; 0 = none)")(
      "current-toward", po::value(&current_toward)->default_value(120.0),
      "deg: the direction the current sets towards (120: across coastal_cold_start's first "
      "leg, a crab angle of 3.6 deg at 8 m/s)")("out", po::value(&out),
                                                "write DIR/align.csv: one row per run and figure")(
      "quiet,q", "no progress on stderr");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-align", argc, argv, opts, &vm); rc >= 0)
    return rc;
  if (seeds < 1) {
    std::cerr << "seanav-align: --seeds must be >= 1 (see --help)\n";
    return 2;
  }
  const bool quiet = vm.count("quiet") > 0;
  try {
    const sim::Scenario sc =
        sim::LoadScenario(sim::FindScenario(scenario_arg, app::DataDirs("scenarios")));
    std::vector<std::string> models;
    {
      std::stringstream ss(models_arg);
      for (std::string m; std::getline(ss, m, ',');) {
        sim::SimulationOptions so;
        so.model = m;
        so.imu_grade = grade;
        if (const std::string err = so.Validate(); !err.empty())
          throw std::invalid_argument("--model/--grade: " + err);
        models.push_back(m);
      }
    }
    const sim::VoyageCache cache(sc);
    std::vector<Row> rows;
    const std::vector<AlignmentMethod> methods = {AlignmentMethod::kWahba,
                                                  AlignmentMethod::kLevelCog};
    std::size_t done = 0;
    const std::size_t total = models.size() * static_cast<std::size_t>(seeds);
    for (const std::string& model : models)
      for (int s = 0; s < seeds; ++s) {
        sim::SimulationOptions so;
        so.imu_grade = grade;
        so.model = model;
        so.seed = first_seed + static_cast<std::uint64_t>(s);
        Dataset full = sim::Simulate(cache, so);
        AddCurrent(current * Eigen::Vector3d(std::cos(current_toward * earth::kDegToRad),
                                             std::sin(current_toward * earth::kDegToRad), 0.0),
                   &full);
        const TimeNs t0 =
            full.info.initial.t;  // the voyage start (the first IMU row ends 1 row later)
        const TimeNs t2 = t0 + SecondsToNs(kAt2);
        const Dataset d = Truncate(full, t2 + SecondsToNs(1.0));
        Row base;
        base.model = model;
        base.seed = so.seed;
        for (AlignmentMethod m : methods) {
          const std::string name = AlignmentMethodName(m);
          for (double at : {kAt1, kAt2}) {
            AlignmentOptions o;
            o.method = m;
            o.window = at;
            const AlignmentResult r = Align(d, o);
            Row row = base;
            row.start = name;
            row.at_s = NsToSeconds(r.t_end - t0);
            row.used = AlignmentMethodName(r.used);
            row.yaw_err = YawError(d, r.t_end, r.initial.q_nb);
            row.yaw_sigma = r.initial.sigma.att(2);
            rows.push_back(row);
            if (at == kAt1) {
              Dataset a = d;
              ApplyAlignment(r, &a);
              Row e = base;
              e.start = "eskf/" + name;
              e.at_s = kAt2;
              e.used = row.used;
              EskfAt(a, MakeEstimator("eskf")->Run(a), t2, &e);
              rows.push_back(e);
            }
          }
        }
        // The ESKF from the data set's own initial estimate (known state, perturbed by its
        // sigmas), at both times.
        const Trajectory given = MakeEstimator("eskf")->Run(d);
        for (double at : {kAt1, kAt2}) {
          Row e = base;
          e.start = "eskf/given";
          e.at_s = at;
          e.used = "given";
          EskfAt(d, given, t0 + SecondsToNs(at), &e);
          rows.push_back(e);
        }
        if (!quiet) std::fprintf(stderr, "\rseanav-align: %zu of %zu runs done", ++done, total);
      }
    if (!quiet) std::fprintf(stderr, "\n");

    std::printf(
        "scenario %s, grade %s, seeds %llu..%llu, current %.2f m/s toward %.0f deg; yaw error in "
        "deg (truth - estimate)\n",
        sc.name.c_str(), grade.c_str(), static_cast<unsigned long long>(first_seed),
        static_cast<unsigned long long>(first_seed + seeds - 1), current, current_toward);
    std::printf("%-10s %-16s %6s %17s %17s %8s %10s %s\n", "model", "start", "at_s",
                "mean|err| +- se", "rms +- se", "max", "mean_sigma", "fallbacks");
    const std::vector<std::string> starts = {"wahba", "level_cog", "eskf/given", "eskf/wahba",
                                             "eskf/level_cog"};
    for (const std::string& model : models)
      for (const std::string& st : starts)
        for (double at : {kAt1, kAt2}) {
          std::vector<double> e, sg;
          std::size_t fallbacks = 0;
          for (const Row& r : rows) {
            if (r.model != model || r.start != st || std::abs(r.at_s - at) > 0.5) continue;
            e.push_back(r.yaw_err * earth::kRadToDeg);
            sg.push_back(r.yaw_sigma * earth::kRadToDeg);
            fallbacks += (st == "wahba" || st == "eskf/wahba") && r.used != "wahba";
          }
          if (e.empty()) continue;
          const Stats x = Summarize(e, sg);
          std::printf("%-10s %-16s %6.0f %8.3f +- %-6.3f %8.3f +- %-6.3f %8.3f %10.3f %zu/%zu\n",
                      model.c_str(), st.c_str(), at, x.mean_abs, x.se_mean_abs, x.rms, x.se_rms,
                      x.max_abs, x.mean_sigma, fallbacks, x.n);
        }
    if (!out.empty()) {
      std::filesystem::create_directories(out);
      const std::string path = out + "/align.csv", tmp = path + ".tmp";
      {
        std::ofstream f(tmp);
        f << "model,seed,start,at_s,used,yaw_err_deg,yaw_sigma_deg\n";
        char buf[256];
        for (const Row& r : rows) {
          std::snprintf(buf, sizeof buf, "%s,%llu,%s,%.3f,%s,%.6f,%.6f\n", r.model.c_str(),
                        static_cast<unsigned long long>(r.seed), r.start.c_str(), r.at_s,
                        r.used.c_str(), r.yaw_err * earth::kRadToDeg,
                        r.yaw_sigma * earth::kRadToDeg);
          f << buf;
        }
        f.close();
        if (!f) throw std::runtime_error(tmp + ": cannot write");
      }
      std::filesystem::rename(tmp, path);
      std::fprintf(stderr, "seanav-align: wrote %s\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "seanav-align: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
