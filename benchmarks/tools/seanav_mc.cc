// seanav-mc: Monte-Carlo runs of estimators on simulated voyages, seeds in parallel; per-run
// figures and their mean with its standard error over seeds (docs/estimators.md,
// "Monte-Carlo runs"). The quick tool for one scenario; seanav-bench (docs/benchmarks.md) runs
// whole suites with their reports.
#include <algorithm>
#include <array>
#include <atomic>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app_common.h"
#include "seanav/bench/runner.h"
#include "seanav/bench/suite.h"
#include "seanav/core/earth.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/sim/provenance.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace po = boost::program_options;
using namespace seanav;
using namespace seanav::sim;

namespace {

// The figures of one estimator on one simulated run.
struct RunFigures {
  std::uint64_t seed = 0;
  std::string model, estimator;
  double rms3d = 0.0;                               ///< m, 3D position error RMS over the epochs
  double nees_pos = 0.0;                            ///< mean position NEES (3 dof)
  std::size_t valid = 0, valid_gated = 0;           ///< position fixes that are not outliers
  std::size_t outliers = 0, outliers_accepted = 0;  ///< position fixes that are
  std::size_t reacquisitions = 0;                   ///< re-acquisitions (all kinds)
  std::vector<int> returns;  ///< per outage: the first accepted position fix after it (1 = first)
  /// Per epoch (time order): |dp|^2 (m^2) and the yaw error component phi_d^2 (rad^2), for the
  /// ratio to a bound; mean NEES of the 5 blocks (position, velocity, attitude, b_g, b_a).
  std::vector<TimeNs> times;
  std::vector<double> err2_pos, err2_yaw;
  double nees[6] = {0, 0, 0, 0, 0, 0};  ///< ... and yaw alone (phi_d, 1 dof)
  /// Calibration states against the simulator's drawn terms, at the last epoch, per block (in
  /// state order): the mean over its elements of (error / sigma)^2, and its NEES (block dof).
  std::vector<std::string> cal_blocks;
  std::vector<int> cal_dof;
  std::vector<double> cal_z2, cal_nees;
};

// A run's Cramer-Rao bounds per epoch (crlb): the 3D position variance and the yaw variance of
// each bound (S, F, L).
struct RunBound {
  std::vector<TimeNs> times;
  std::vector<double> pos[3], yaw[3];  ///< [S, F, L], m^2 and rad^2
};

// A fix is an outlier when its actual error (against the truth's antenna at its stamp) lies
// outside the 99.99% ellipsoid of its own stated covariance (chi-square, 3 dof: 21.1).
constexpr double kOutlierChi2 = 21.108;

RunFigures Score(const Dataset& d, const Trajectory& t, const std::string& model,
                 const std::string& estimator) {
  RunFigures f;
  f.seed = d.info.seed;
  f.model = model;
  f.estimator = estimator;
  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  const eval::Summary s = eval::Summarize(e);
  f.rms3d = s.norm3d.rms;
  f.nees_pos = s.mean_nees_pos;
  std::size_t n_nees[6] = {0, 0, 0, 0, 0, 0};
  for (std::size_t k = 0; k < e.epochs.size(); ++k) {
    const eval::EpochError& x = e.epochs[k];
    f.times.push_back(x.t);
    f.err2_pos.push_back(x.dp_n.squaredNorm());
    f.err2_yaw.push_back(x.phi_n(2) * x.phi_n(2));
    const EstimateEpoch& est = t.epochs[k];  // ComputeErrors keeps the epochs' order
    const double yaw = est.has_covariance && t.has_attitude
                           ? x.phi_n(2) * x.phi_n(2) / est.P(kAtt + 2, kAtt + 2)
                           : NAN;
    const double v[6] = {x.nees_pos, x.nees_vel, x.nees_att, x.nees_bg, x.nees_ba, yaw};
    for (int i = 0; i < 6; ++i)
      if (std::isfinite(v[i])) {
        f.nees[i] += v[i];
        ++n_nees[i];
      }
  }
  for (int i = 0; i < 6; ++i) f.nees[i] = n_nees[i] ? f.nees[i] / n_nees[i] : NAN;
  // Calibration estimates at the last epoch against the drawn terms (what the simulator records
  // of them; in the calibration model they are the estimators' exact truth).
  if (t.layout.dim() > kErrorStateDim && !t.epochs.empty()) {
    const sim::Provenance prov = sim::ReadProvenance(d.info);
    const EstimateEpoch& last = t.epochs.back();
    if (prov.has_realistic_imu && last.calibration.size() == t.layout.dim() - kErrorStateDim) {
      const Eigen::VectorXd truth = sim::DrawnCalibration(prov.drawn, t.layout);
      const Eigen::VectorXd err = truth - last.calibration;
      for (const std::string& name : t.layout.CalibrationNames()) {
        const int o = t.layout.Offset(name) - kErrorStateDim, n = t.layout.Size(name);
        const Eigen::VectorXd eb = err.segment(o, n);
        const Eigen::MatrixXd P = last.calibration_P.block(o, o, n, n);
        double z2 = 0.0;
        for (int i = 0; i < n; ++i) z2 += eb(i) * eb(i) / P(i, i);
        f.cal_blocks.push_back(name);
        f.cal_dof.push_back(n);
        f.cal_z2.push_back(z2 / n);
        f.cal_nees.push_back(eb.dot(P.ldlt().solve(eb)));
      }
    }
  }
  // Which fixes are outliers.
  std::map<TimeNs, bool> outlier;
  const TimeNs latency = SecondsToNs(d.info.gnss.latency);
  for (const GnssFix& fix : d.gnss) {
    if (fix.t < d.truth.front().t || fix.t > d.truth.back().t) continue;
    const TruthRecord x = eval::TruthAt(d.truth, fix.t, d.info.earth);
    const Eigen::Vector3d err = earth::NedDifference(fix.pos, x.antenna);
    outlier[fix.t - latency] = eval::Mahalanobis2(err, fix.PositionCovariance()) > kOutlierChi2;
  }
  std::vector<const Innovation*> pos;
  for (const Innovation& in : t.innovations) {
    if (in.reacquire_scale > 0.0) ++f.reacquisitions;
    if (in.kind != "gnss_position") continue;
    pos.push_back(&in);
    const auto it = outlier.find(in.t);
    if (it == outlier.end()) continue;
    if (it->second) {
      ++f.outliers;
      f.outliers_accepted += !in.rejected;
    } else {
      ++f.valid;
      f.valid_gated += in.rejected;
    }
  }
  // Outages (gaps in the fixes, as the report finds them): count the position updates from the
  // first fix after each until one is accepted.
  const TimeNs nominal = SecondsToNs(1.0 / d.info.gnss.rate_hz);
  for (const eval::Outage& o : eval::FindOutages(eval::FixTimes(d.gnss), nominal)) {
    std::size_t j = std::lower_bound(pos.begin(), pos.end(), o.end - latency,
                                     [](const Innovation* in, TimeNs at) { return in->t < at; }) -
                    pos.begin();
    int n = 0;
    for (; j < pos.size(); ++j) {
      ++n;
      if (!pos[j]->rejected) break;
    }
    f.returns.push_back(j < pos.size() ? n : -1);  // -1: never accepted again
  }
  return f;
}

struct MeanSe {
  double mean = 0.0, se = 0.0;
  std::size_t n = 0;
};
MeanSe Stat(const std::vector<double>& v) {
  MeanSe r;
  r.n = v.size();
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double s2 = 0.0;
    for (double x : v) s2 += (x - r.mean) * (x - r.mean);
    r.se = std::sqrt(s2 / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
  return r;
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');)
    if (!x.empty()) v.push_back(x);
  return v;
}

RunBound BoundOf(const Trajectory& t) {
  RunBound b;
  for (const BoundEpoch& e : t.bounds) {
    b.times.push_back(e.t);
    const Vector15d* s[3] = {&e.smoothing, &e.filtering, &e.lag};
    for (int i = 0; i < 3; ++i) {
      b.pos[i].push_back(s[i]->segment<3>(kPos).squaredNorm());
      b.yaw[i].push_back((*s[i])(kAtt + 2) * (*s[i])(kAtt + 2));
    }
  }
  return b;
}

// The bound an estimator label is compared with (seanav::bench's rule; the unaided ins and gnss,
// which it gives none, count as filters here): 0 S, 1 F, 2 L.
int BoundFor(const std::string& label) {
  const std::string name = label.substr(0, label.find(':'));
  const std::string b = bench::BoundFor(name, label.find("/online") != std::string::npos);
  return b == "S" ? 0 : b == "L" ? 2 : 1;
}

// An estimator entry: NAME[:KEY=VALUE[:KEY=VALUE...]], its own options after the common ones.
struct EstimatorSpec {
  std::string label, name;
  OptionValues own;
};
EstimatorSpec ParseSpec(const std::string& text) {
  EstimatorSpec e;
  e.label = text;
  std::stringstream ss(text);
  std::getline(ss, e.name, ':');
  for (std::string kv; std::getline(ss, kv, ':');) e.own.push_back(ParseOptionAssignment(kv));
  return e;
}

using bench::HasOption;  // the one of seanav-bench's suites

// The common options the estimator has, then its own.
OptionValues OptionsFor(const EstimatorSpec& e, const OptionValues& common) {
  OptionValues v;
  for (const auto& kv : common)
    if (HasOption(e.name, kv.first)) v.push_back(kv);
  v.insert(v.end(), e.own.begin(), e.own.end());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_arg, grade, models_arg, estimators_arg, options_file;
  std::vector<std::string> sets;
  std::uint64_t first_seed = 0;
  int seeds = 20, jobs = 0;
  po::options_description opts(
      "seanav-mc: Monte-Carlo runs of estimators on simulated voyages (docs/estimators.md)\n\n"
      "Usage: seanav-mc --scenario NAME|FILE [--grade G] [--model matched,realistic]\n"
      "                 [--estimator eskf,rts] [--seeds N] [--first-seed S] [--jobs J]\n"
      "                 [--set KEY=VALUE ...]\n\n"
      "Simulates each seed in each model, runs every estimator on the same data and prints per\n"
      "run: 3D position RMS (m), mean position NEES (3 dof), the share of valid position fixes\n"
      "gated, outliers accepted, re-acquisitions, and for each GNSS outage the first accepted\n"
      "position fix after it. Then the mean over seeds with its standard error, the mean NEES of\n"
      "each 3-dof block, with --bound each estimator's RMS over the Cramer-Rao bound, and, with\n"
      "two models, the per-seed ratio of the second's RMS to the first's. `window` is scored\n"
      "twice: its lagged estimates and its online ones (window/online). Estimators with\n"
      "calibration states (--set calibration=...) on data that record the drawn terms are\n"
      "scored on them too: error over sigma and NEES per block at the last epoch.\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "scenario", po::value(&scenario_arg), "scenario name (data/scenarios) or YAML file")(
      "grade", po::value(&grade)->default_value("industrial"), "IMU grade")(
      "model", po::value(&models_arg)->default_value("matched"),
      "sensor models, comma-separated: matched, realistic, calibration")(
      "estimator", po::value(&estimators_arg)->default_value("eskf"),
      "estimators, comma-separated (seanav-run --list), each NAME or "
      "NAME:KEY=VALUE[:KEY=VALUE...] with its own options (eskf:reacquire_after=0)")(
      "seeds", po::value(&seeds)->default_value(20), "number of seeds")(
      "first-seed", po::value(&first_seed)->default_value(0), "the first seed")(
      "jobs,j", po::value(&jobs)->default_value(0), "parallel runs (0 = the number of cores)")(
      "set", po::value(&sets)->composing(),
      "KEY=VALUE: an option of every estimator that has it (repeatable)")(
      "bound",
      "also run crlb on the model-matched runs (on calibration runs with every IMU block: the "
      "augmented bound) and print each estimator's RMS over its bound "
      "(batch, rts: smoothing; window: lag; filters and window/online: filtering), with the "
      "bound averaged over the seeds, and the mean NEES of every 3-dof block")(
      "quiet,q", "no progress on stderr");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-mc", argc, argv, opts, &vm); rc >= 0) return rc;
  if (scenario_arg.empty()) {
    std::cerr << "seanav-mc: --scenario is required (see --help)\n";
    return 2;
  }
  if (seeds < 1 || jobs < 0) {
    std::cerr << "seanav-mc: --seeds must be >= 1 and --jobs >= 0\n";
    return 2;
  }
  const bool quiet = vm.count("quiet") > 0;
  try {
    const Scenario sc = LoadScenario(FindScenario(scenario_arg, app::DataDirs("scenarios")));
    const std::vector<std::string> models = SplitList(models_arg);
    std::vector<std::string> estimators;  // labels
    std::vector<EstimatorSpec> specs;
    for (const std::string& x : SplitList(estimators_arg)) {
      specs.push_back(ParseSpec(x));
      estimators.push_back(x);
      if (specs.back().name == "window") estimators.push_back(x + "/online");
    }
    const bool with_bound = vm.count("bound") > 0;
    const EstimatorSpec crlb_spec = ParseSpec("crlb");
    if (with_bound) (void)MakeEstimator("crlb", OptionsFor(crlb_spec, OptionValues{}));
    OptionValues options;
    for (const std::string& s : sets) options.push_back(ParseOptionAssignment(s));
    // Fail on a bad estimator, option, grade or model before any run.
    for (const EstimatorSpec& e : specs) (void)MakeEstimator(e.name, OptionsFor(e, options));
    for (const std::string& m : models) {
      SimulationOptions so;
      so.model = m;
      so.imu_grade = grade;
      if (const std::string err = so.Validate(); !err.empty())
        throw std::invalid_argument("--model/--grade: " + err);
    }
    std::size_t unused = 0;
    for (const auto& kv : options) {
      bool used = false;
      for (const EstimatorSpec& e : specs) used = used || HasOption(e.name, kv.first);
      if (!used) {
        std::fprintf(stderr, "seanav-mc: no estimator given has option '%s'\n", kv.first.c_str());
        ++unused;
      }
    }
    if (unused) return 2;

    struct Job {
      std::uint64_t seed;
      std::string model;
    };
    std::vector<Job> work;
    for (int s = 0; s < seeds; ++s)
      for (const std::string& m : models) work.push_back({first_seed + s, m});
    std::vector<std::vector<RunFigures>> results(work.size());
    std::vector<RunBound> bounds(work.size());
    std::vector<std::vector<std::string>> logs(work.size());
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex io;
    const int n_threads = std::max(
        1, std::min<int>(jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()),
                         static_cast<int>(work.size())));
    std::string first_error;
    auto worker = [&] {
      for (;;) {
        const std::size_t k = next++;
        if (k >= work.size()) return;
        try {
          SimulationOptions so;
          so.imu_grade = grade;
          so.model = work[k].model;
          so.seed = work[k].seed;
          const Dataset d = Simulate(sc, so);
          if (with_bound && work[k].model == "matched")
            bounds[k] = BoundOf(MakeEstimator("crlb", OptionsFor(crlb_spec, options))->Run(d));
          // The calibration model draws exactly the IMU blocks: its bound is the augmented
          // state's (crlb with every IMU block).
          if (with_bound && work[k].model == "calibration") {
            OptionValues augmented = options;
            augmented.push_back({"calibration", "imu"});
            bounds[k] = BoundOf(MakeEstimator("crlb", OptionsFor(crlb_spec, augmented))->Run(d));
          }
          for (const EstimatorSpec& e : specs) {
            const Trajectory t = MakeEstimator(e.name, OptionsFor(e, options))->Run(d);
            results[k].push_back(Score(d, t, work[k].model, e.label));
            if (!t.online.empty()) {
              Trajectory online = t;
              online.epochs = t.online;
              results[k].push_back(Score(d, online, work[k].model, e.label + "/online"));
            }
            for (const std::string& l : t.log)
              logs[k].push_back(e.label + " " + work[k].model + " seed " +
                                std::to_string(work[k].seed) + ": " + l);
          }
        } catch (const std::exception& ex) {
          std::lock_guard<std::mutex> lock(io);
          if (first_error.empty()) first_error = ex.what();
        }
        const std::size_t n = ++done;
        if (!quiet) {
          std::lock_guard<std::mutex> lock(io);
          std::fprintf(stderr, "\rseanav-mc: %zu of %zu runs done", n, work.size());
        }
      }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < n_threads; ++i) pool.emplace_back(worker);
    for (std::thread& th : pool) th.join();
    if (!quiet) std::fprintf(stderr, "\n");
    if (!first_error.empty()) throw std::runtime_error(first_error);
    for (const auto& l : logs)
      for (const std::string& line : l) std::fprintf(stderr, "%s\n", line.c_str());

    std::printf("scenario %s, grade %s, seeds %llu..%llu\n\n", sc.name.c_str(), grade.c_str(),
                static_cast<unsigned long long>(first_seed),
                static_cast<unsigned long long>(first_seed + seeds - 1));
    std::printf("%-5s %-10s %-24s %9s %9s %12s %12s %6s  %s\n", "seed", "model", "estimator",
                "rms3d_m", "nees_pos", "valid_gated", "outl_accept", "reacq",
                "first accepted fix after each outage");
    for (const auto& rs : results)
      for (const RunFigures& f : rs) {
        std::string ret;
        for (int n : f.returns) ret += (ret.empty() ? "" : " ") + std::to_string(n);
        std::printf("%-5llu %-10s %-24s %9.3f %9.2f %5zu/%-6zu %5zu/%-6zu %6zu  %s\n",
                    static_cast<unsigned long long>(f.seed), f.model.c_str(), f.estimator.c_str(),
                    f.rms3d, f.nees_pos, f.valid_gated, f.valid, f.outliers_accepted, f.outliers,
                    f.reacquisitions, ret.c_str());
      }
    std::printf("\nmean over seeds +- standard error\n");
    std::printf("%-10s %-24s %18s %16s %18s %14s %8s %s\n", "model", "estimator", "rms3d_m",
                "nees_pos", "valid_gated_%", "outl_accept_%", "reacq", "worst return");
    for (const std::string& m : models)
      for (const std::string& e : estimators) {
        std::vector<double> rms, nees, gated;
        std::size_t out = 0, acc = 0, reacq = 0;
        int worst = 0;
        for (const auto& rs : results)
          for (const RunFigures& f : rs) {
            if (f.model != m || f.estimator != e) continue;
            rms.push_back(f.rms3d);
            nees.push_back(f.nees_pos);
            gated.push_back(f.valid ? 100.0 * f.valid_gated / f.valid : 0.0);
            out += f.outliers;
            acc += f.outliers_accepted;
            reacq += f.reacquisitions;
            for (int n : f.returns) worst = (n < 0 || worst < 0) ? -1 : std::max(worst, n);
          }
        const MeanSe a = Stat(rms), b = Stat(nees), c = Stat(gated);
        std::printf(
            "%-10s %-24s %9.3f +- %-5.3f %8.2f +- %-5.2f %8.3f +- %-6.3f %7.2f (%zu/%zu) %8zu %d\n",
            m.c_str(), e.c_str(), a.mean, a.se, b.mean, b.se, c.mean, c.se,
            out ? 100.0 * acc / out : 0.0, acc, out, reacq, worst);
      }
    // Per model with a bound: matched (the 15's) and calibration (the augmented state's).
    for (const std::string& bound_model : {std::string("matched"), std::string("calibration")}) {
      if (!with_bound) break;
      if (std::find(models.begin(), models.end(), bound_model) == models.end()) continue;
      // The bound averaged over the seeds (each seed's true biases differ), per epoch, then
      // over the epochs; each seed's RMS over it; mean, standard error and 95% interval.
      std::map<TimeNs, std::array<double, 6>> sum;
      std::size_t n_bound = 0;
      for (std::size_t k = 0; k < bounds.size(); ++k) {
        const RunBound& b = bounds[k];
        if (b.times.empty() || work[k].model != bound_model) continue;
        ++n_bound;
        for (std::size_t i = 0; i < b.times.size(); ++i) {
          std::array<double, 6>& a = sum[b.times[i]];
          for (int j = 0; j < 3; ++j) {
            a[static_cast<std::size_t>(j)] += b.pos[j][i];
            a[static_cast<std::size_t>(3 + j)] += b.yaw[j][i];
          }
        }
      }
      std::printf(
          "\nRMS over the Cramer-Rao bound (%s runs%s, bound averaged over %zu seeds; "
          "mean +- standard error [95%% interval])\n",
          bound_model.c_str(),
          bound_model == "calibration" ? ": the augmented state's, every IMU block" : "", n_bound);
      std::printf("%-24s %5s %32s %32s %8s\n", "estimator", "bound", "3D position per seed",
                  "yaw per seed", "pooled");
      const char* bound_names[3] = {"S", "F", "L"};
      for (const std::string& e : estimators) {
        const int which = BoundFor(e);
        std::vector<double> rp, ry;
        double pooled_e = 0.0, pooled_b = 0.0;  // all seeds' squared errors over the bound's
        for (const auto& rs : results)
          for (const RunFigures& f : rs) {
            if (f.model != bound_model || f.estimator != e) continue;
            double ep = 0.0, ey = 0.0, bp = 0.0, by = 0.0;
            std::size_t n = 0;
            for (std::size_t i = 0; i < f.times.size(); ++i) {
              const auto it = sum.find(f.times[i]);
              if (it == sum.end()) continue;
              ep += f.err2_pos[i];
              ey += f.err2_yaw[i];
              bp += it->second[static_cast<std::size_t>(which)] / n_bound;
              by += it->second[static_cast<std::size_t>(3 + which)] / n_bound;
              ++n;
            }
            if (n == 0 || bp <= 0.0 || by <= 0.0) continue;
            rp.push_back(std::sqrt(ep / bp));
            ry.push_back(std::sqrt(ey / by));
            pooled_e += ep;
            pooled_b += bp;
          }
        const MeanSe a = Stat(rp), b = Stat(ry);
        std::printf("%-24s %5s %8.3f +- %.3f [%.3f, %.3f] %8.3f +- %.3f [%.3f, %.3f] %8.3f\n",
                    e.c_str(), bound_names[which], a.mean, a.se, a.mean - 1.96 * a.se,
                    a.mean + 1.96 * a.se, b.mean, b.se, b.mean - 1.96 * b.se, b.mean + 1.96 * b.se,
                    pooled_b > 0.0 ? std::sqrt(pooled_e / pooled_b) : NAN);
      }
    }
    std::printf(
        "\nmean NEES per block over epochs, mean +- standard error over seeds (3 for a "
        "consistent 3-dof block, 1 for yaw)\n");
    std::printf("%-10s %-24s %16s %16s %16s %16s %16s %16s\n", "model", "estimator", "position",
                "velocity", "attitude", "gyro bias", "accel bias", "yaw");
    for (const std::string& m : models)
      for (const std::string& e : estimators) {
        std::vector<double> v[6];
        for (const auto& rs : results)
          for (const RunFigures& f : rs)
            if (f.model == m && f.estimator == e)
              for (int i = 0; i < 6; ++i)
                if (std::isfinite(f.nees[i])) v[i].push_back(f.nees[i]);
        std::printf("%-10s %-24s", m.c_str(), e.c_str());
        for (int i = 0; i < 6; ++i) {
          const MeanSe a = Stat(v[i]);
          std::printf(" %8.3f +- %-5.3f", a.mean, a.se);
        }
        std::printf("\n");
      }
    // Calibration states, where any estimator estimated them on data that record the truth.
    bool any_cal = false;
    for (const auto& rs : results)
      for (const RunFigures& f : rs) any_cal = any_cal || !f.cal_blocks.empty();
    if (any_cal) {
      std::printf(
          "\ncalibration states at the last epoch against the simulator's drawn terms, over "
          "seeds (mean +- standard error): RMS of each element's error over its sigma (1 if "
          "consistent) and the block's NEES (its dof if consistent)\n");
      std::printf("%-12s %-24s %-20s %4s %18s %20s\n", "model", "estimator", "block", "dof",
                  "rms err/sigma", "NEES");
      for (const std::string& m : models)
        for (const std::string& e : estimators) {
          std::map<std::string, std::vector<double>> z2, nees;
          std::map<std::string, int> dof;
          std::vector<std::string> order;
          for (const auto& rs : results)
            for (const RunFigures& f : rs) {
              if (f.model != m || f.estimator != e) continue;
              for (std::size_t b = 0; b < f.cal_blocks.size(); ++b) {
                const std::string& name = f.cal_blocks[b];
                if (!dof.count(name)) order.push_back(name);
                dof[name] = f.cal_dof[b];
                z2[name].push_back(f.cal_z2[b]);
                nees[name].push_back(f.cal_nees[b]);
              }
            }
          for (const std::string& name : order) {
            // RMS = sqrt(mean z^2); its standard error from the per-seed means by the delta
            // method, se(sqrt(x)) = se(x) / (2 sqrt(x)).
            const MeanSe a = Stat(z2[name]), b = Stat(nees[name]);
            const double rms = std::sqrt(a.mean);
            std::printf("%-12s %-24s %-20s %4d %9.3f +- %-6.3f %10.2f +- %-6.2f\n", m.c_str(),
                        e.c_str(), name.c_str(), dof[name], rms, rms > 0 ? a.se / (2.0 * rms) : 0.0,
                        b.mean, b.se);
          }
        }
    }
    if (models.size() == 2) {
      std::printf("\nper-seed ratio of rms3d, %s / %s (mean +- standard error)\n",
                  models[1].c_str(), models[0].c_str());
      for (const std::string& e : estimators) {
        std::map<std::uint64_t, double> a, b;
        for (const auto& rs : results)
          for (const RunFigures& f : rs)
            if (f.estimator == e) (f.model == models[0] ? a : b)[f.seed] = f.rms3d;
        std::vector<double> r;
        for (const auto& [seed, x] : a)
          if (b.count(seed) && x > 0.0) r.push_back(b[seed] / x);
        const MeanSe s = Stat(r);
        double worst = 0.0;
        for (double x : r) worst = std::max(worst, x);
        std::printf("%-24s %.3f +- %.3f (largest %.3f, %zu seeds)\n", e.c_str(), s.mean, s.se,
                    worst, s.n);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "seanav-mc: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
