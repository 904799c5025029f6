// seanav-run: one estimator on one data set; writes its estimate and prints its metrics.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app_common.h"
#include "seanav/bench/suite.h"
#include "seanav/core/dataset.h"
#include "seanav/core/imu_faults.h"
#include "seanav/core/measurement.h"
#include "seanav/core/so3.h"
#include "seanav/core/trajectory_io.h"
#include "seanav/core/tum.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/dropped.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/sim/provenance.h"
#include "seanav/solvers/alignment.h"
#include "seanav/solvers/estimator.h"
#include "seanav/solvers/smoother.h"

namespace po = boost::program_options;
using namespace seanav;

namespace {

// --list: every estimator, then each option with its default, type or unit, range and help.
void PrintEstimators() {
  for (const EstimatorInfo& e : Estimators()) {
    std::printf("%-10s %s\n", e.name.c_str(), e.description.c_str());
    const std::vector<OptionInfo> options = e.options();
    if (options.empty()) std::printf("           (no options)\n");
    for (const OptionInfo& o : options) {
      std::string kind = o.unit.empty() ? o.type : o.unit;
      if (!o.range.empty()) kind += " " + o.range;
      std::printf("    %-22s = %-8s  %-24s %s\n", o.name.c_str(), o.value.c_str(), kind.c_str(),
                  o.help.c_str());
    }
    std::printf("\n");
  }
  std::printf("Measurement kinds (the option 'use' takes their names; docs/measurements.md):\n");
  for (const MeasurementKindInfo* k : MeasurementKinds()) {
    std::string components;
    for (const std::string& c : k->components) components += (components.empty() ? "" : ",") + c;
    std::printf("    %-22s [%s] %s\n", k->kind.c_str(), components.c_str(), k->description.c_str());
  }
  std::printf(
      "\nSet an option with --set NAME=VALUE (repeatable) or --options FILE.yaml (a mapping\n"
      "NAME: VALUE); units as listed. The options used are written to OUT/options.yaml.\n");
}

// IMU stamps later by dt (s), said the other way round: every fix dt earlier. Fixes that leave
// the IMU's span are dropped; their number is returned.
std::size_t ShiftGnss(double dt, TimeNs t0, TimeNs t_last, std::vector<GnssFix>* fixes) {
  std::vector<GnssFix> kept;
  for (GnssFix f : *fixes) {
    f.t -= SecondsToNs(dt);
    if (f.t > t0 && f.t <= t_last) kept.push_back(f);
  }
  const std::size_t lost = fixes->size() - kept.size();
  *fixes = std::move(kept);
  return lost;
}

// The IMU-GNSS time offset that best explains the data to eskf: the innovations' negative
// log-likelihood (eval::InnovationNegLogLikelihood, NIS capped at 50) over a grid of 25 offsets
// in [-range, range], refined by a parabola through the best and its neighbours.
double EstimateTimeOffset(const Dataset& d, double range) {
  const auto eskf = MakeEstimator("eskf", {});
  const TimeNs t_last = d.imu.empty() ? 0 : d.imu.back().t;
  const int n = 25;
  std::vector<double> dt(n), nll(n);
  std::printf("time offset (IMU stamps + dt)  innovation -log L   fixes used\n");
  for (int i = 0; i < n; ++i) {
    dt[i] = -range + 2.0 * range * i / (n - 1);
    Dataset s = d;
    ShiftGnss(dt[i], d.info.initial.t, t_last, &s.gnss);
    nll[i] = eval::InnovationNegLogLikelihood(eskf->Run(s).innovations, 50.0);
    std::printf("  %+9.4f s                     %14.1f   %zu\n", dt[i], nll[i], s.gnss.size());
  }
  const int b = static_cast<int>(std::min_element(nll.begin(), nll.end()) - nll.begin());
  double best = dt[b];
  if (b > 0 && b < n - 1) {
    const double den = nll[b - 1] - 2.0 * nll[b] + nll[b + 1];
    if (den > 0.0) best += 0.5 * (dt[1] - dt[0]) * (nll[b - 1] - nll[b + 1]) / den;
  } else {
    std::fprintf(stderr,
                 "seanav-run: the best time offset lies at the edge of [-%g, %g] s: widen "
                 "--estimate-time-offset\n",
                 range, range);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string name, dataset, out, options_file, drop_arg, point_arg, align_arg, score_quality_arg;
  double offset_range = 0.0;
  std::vector<std::string> sets;
  po::options_description opts(
      "seanav-run: run one estimator on a data set (docs/estimators.md)\n\n"
      "Usage: seanav-run --estimator NAME --dataset DIR [--out DIR] [--dense]\n"
      "                  [--set KEY=VALUE ...] [--options FILE.yaml] [--drop-gnss START:LEN,...]\n"
      "                  [--point FWD,RIGHT,DOWN]\n"
      "       seanav-run --list\n\n"
      "Writes DIR/estimate.csv (epochs with 1-sigma), innovations.csv, errors.csv (if the data\n"
      "set has a truth), options.yaml (every option used), calibration.csv (with calibration\n"
      "blocks: each epoch's estimates and 1-sigma) and, with --dense, estimate_dense.csv;\n"
      "`window` also writes estimate_online.csv (its newest state at each epoch) and `crlb`\n"
      "writes bound.csv (the smoothing, filtering and lag bounds' sigmas) instead of estimates;\n"
      "estimate.tum and truth.tum: the epochs and the truth as TUM files for evo (local level\n"
      "NED at the initial position; docs/estimators.md). Prints the metrics.\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "list", "list the estimators and their options (defaults, units, ranges)")(
      "estimator,e", po::value(&name), "estimator name (see --list)")(
      "dataset,d", po::value(&dataset), "data set folder (docs/dataset_format.md)")(
      "out,o", po::value(&out), "output folder (created); without it nothing is written")(
      "dense", "also output the state at every IMU row (the option dense_output=true)")(
      "set", po::value(&sets)->composing(),
      "an estimator option, KEY=VALUE (repeatable; later ones win; see --list)")(
      "options", po::value(&options_file),
      "a YAML file of estimator options (a mapping KEY: VALUE); --set overrides it")(
      "drop-gnss", po::value(&drop_arg),
      "START:LEN[,START:LEN...] (s on the data set's time base): withhold the GNSS fixes in "
      "these windows from the estimator and score its estimate against them (the dense output "
      "where it has one; dropped.csv with --out)")(
      "score-quality", po::value(&score_quality_arg),
      "Q[,Q...]: score only the withheld fixes of these quality flags (RTKLIB's Q, 1 = RTK "
      "fixed; the data set's gnss.quality column); default: every withheld fix")(
      "point", po::value(&point_arg),
      "FWD,RIGHT,DOWN (m, body axes, from the IMU): write the estimate's positions (and their "
      "covariance) at this point of the vessel instead of the IMU; the metrics printed stay at "
      "the IMU")(
      "align", po::value(&align_arg)->default_value("given"),
      "given (the data set's initial estimate), wahba or level_cog: align over the first 60 s "
      "and start there, dropping the data before (docs/alignment.md)")(
      "estimate-time-offset", po::value(&offset_range),
      "R (s): estimate a constant IMU-GNSS time offset in [-R, R] before the run, by the "
      "innovations' likelihood of eskf runs over a grid, and run with it (docs/logs.md)");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-run", argc, argv, opts, &vm); rc >= 0) return rc;
  if (vm.count("list")) {
    PrintEstimators();
    return 0;
  }
  if (name.empty() || dataset.empty()) {
    std::cerr << "seanav-run: --estimator and --dataset are required (see --help)\n";
    return 2;
  }
  try {
    OptionValues values;
    if (!options_file.empty()) values = app::ReadOptionsFile(options_file, name);
    std::vector<eval::DropWindow> drops;
    if (!drop_arg.empty()) drops = eval::ParseDropWindows(drop_arg);
    eval::DropScoreOptions score_options;
    if (!score_quality_arg.empty()) {
      if (drops.empty()) throw std::invalid_argument("--score-quality needs --drop-gnss");
      std::stringstream ss(score_quality_arg);
      for (std::string q; std::getline(ss, q, ',');) {
        char* end = nullptr;
        const long v = std::strtol(q.c_str(), &end, 10);
        if (q.empty() || *end != '\0' || v < 0 || v > 99)
          throw std::invalid_argument("--score-quality: expected flags Q[,Q...] (0-99), got '" + q +
                                      "'");
        score_options.qualities.push_back(static_cast<int>(v));
      }
    }
    if (vm.count("dense") || (!drops.empty() && bench::HasOption(name, "dense_output")))
      values.emplace_back("dense_output", "true");
    for (const std::string& s : sets) values.push_back(ParseOptionAssignment(s));
    const auto est = MakeEstimator(name, values);
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    if (!point_arg.empty()) {
      char tail = 0;
      if (std::sscanf(point_arg.c_str(), "%lf,%lf,%lf%c", &point.x(), &point.y(), &point.z(),
                      &tail) != 3 ||
          !point.allFinite())
        throw std::invalid_argument("--point: expected FWD,RIGHT,DOWN in metres, got '" +
                                    point_arg + "'");
    }
    const auto t0 = std::chrono::steady_clock::now();
    Dataset d = ReadDataset(dataset);
    eval::DroppedFixes dropped;
    if (!drops.empty()) {
      dropped = eval::DropGnss(d.gnss, drops);
      d.gnss = dropped.kept;
      std::fprintf(stderr, "seanav-run: %zu GNSS fixes withheld in %zu windows, %zu kept\n",
                   dropped.dropped.size(), drops.size(), dropped.kept.size());
    }
    if (offset_range != 0.0) {
      if (!(offset_range > 0.0 && offset_range <= 5.0))
        throw std::invalid_argument("--estimate-time-offset: expected a range in (0, 5] s");
      const double off = EstimateTimeOffset(d, offset_range);
      const TimeNs t_last = d.imu.empty() ? 0 : d.imu.back().t;
      const std::size_t lost = ShiftGnss(off, d.info.initial.t, t_last, &d.gnss);
      for (GnssFix& f : dropped.dropped) f.t -= SecondsToNs(off);  // scored on the same clock
      std::printf(
          "time offset estimated: %+.4f s added to the IMU stamps (on top of the data set's); "
          "%zu fixes left the IMU's span\n",
          off, lost);
    }
    AlignmentOptions align;
    if (!ParseAlignmentMethod(align_arg, &align.method))
      throw std::invalid_argument("--align: expected given, wahba or level_cog, got " + align_arg);
    if (align.method != AlignmentMethod::kGiven) {
      const AlignmentResult a = Align(d, align);
      const AlignmentDropped n = ApplyAlignment(a, &d);
      const so3::EulerZYX<double> e = so3::EulerFromQuat(a.initial.q_nb);
      const Eigen::Vector3d s = a.initial.sigma.att * earth::kRadToDeg;
      std::fprintf(
          stderr, "seanav-run: aligned at %.3f s (%s); dropped %zu IMU, %zu GNSS, %zu other rows\n",
          NsToSeconds(a.t_end), a.note.c_str(), n.imu, n.gnss, n.series);
      std::fprintf(stderr,
                   "seanav-run: aligned attitude roll %.3f, pitch %.3f, yaw %.3f deg; 1-sigma "
                   "of phi_n (N, E, D) %.3f, %.3f, %.3f deg\n",
                   e.roll * earth::kRadToDeg, e.pitch * earth::kRadToDeg, e.yaw * earth::kRadToDeg,
                   s.x(), s.y(), s.z());
    }
    // The simulator's record is not the estimators' business, but a broken one is an error.
    (void)sim::ReadProvenance(d.info);
    const auto t1 = std::chrono::steady_clock::now();
    const Trajectory t_est = est->Run(d);
    const Trajectory& t = t_est;
    const auto t2 = std::chrono::steady_clock::now();
    const double read_s = std::chrono::duration<double>(t1 - t0).count();
    const double run_s = std::chrono::duration<double>(t2 - t1).count();
    const double span = d.imu.empty() ? 0.0 : NsToSeconds(d.imu.back().t - d.info.initial.t);
    std::printf("data set    %s: %zu IMU rows, %zu GNSS fixes, %.1f s\n", d.info.name.c_str(),
                d.imu.size(), d.gnss.size(), span);
    std::printf("estimator   %s: %zu epochs; read %.3f s, estimate %.3f s (%.0f x real time)\n",
                name.c_str(), t.epochs.size(), read_s, run_s, run_s > 0 ? span / run_s : 0.0);
    // IMU faults found in the rows (core/imu_faults.h): gaps are propagated across, saturated
    // and stuck axes are only reported.
    for (const ImuFault& f : DetectImuFaults(d.imu, d.info.initial.t).faults)
      std::printf("imu fault   %s\n", FormatImuFault(f, d.info.initial.t).c_str());
    for (const std::string& line : t.log)
      std::fprintf(stderr, "%s: %s\n", name.c_str(), line.c_str());
    std::size_t rejected = 0;
    std::map<std::string, std::size_t> reacquired;
    for (const Innovation& in : t.innovations) {
      rejected += in.rejected;
      if (in.reacquire_scale > 0.0) ++reacquired[in.kind];
    }
    if (!t.innovations.empty()) {
      std::string re;
      std::size_t n_re = 0;
      for (const auto& [kind, n] : reacquired) {
        re += (re.empty() ? "" : ", ") + kind + " " + std::to_string(n);
        n_re += n;
      }
      std::printf(
          "updates     %zu measurement updates, %zu rejected by the chi-square gate, %zu "
          "re-acquisitions%s\n",
          t.innovations.size(), rejected, n_re, re.empty() ? "" : (" (" + re + ")").c_str());
    }
    // The calibration estimates at the last epoch, with the simulator's drawn values where the
    // data set records them.
    if (t.layout.dim() > kErrorStateDim && !t.epochs.empty() &&
        t.epochs.back().calibration.size() == t.layout.dim() - kErrorStateDim) {
      const EstimateEpoch& last = t.epochs.back();
      Eigen::VectorXd truth;
      const sim::Provenance prov = sim::ReadProvenance(d.info);
      if (prov.has_realistic_imu) truth = sim::DrawnCalibration(prov.drawn, t.layout);
      std::printf("calibration at t = %s s (estimate +- 1-sigma%s)\n", FormatTime(last.t).c_str(),
                  truth.size() ? "; the simulator's drawn value, and the error in sigmas" : "");
      const std::vector<std::string> cols = CalibrationColumns(t.layout);
      for (std::size_t i = 0; i < cols.size(); ++i) {
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        const double sig = std::sqrt(std::max(0.0, last.calibration_P(k, k)));
        std::printf("  %-40s %+12.4e +- %10.3e", cols[i].c_str(), last.calibration(k), sig);
        if (truth.size())
          std::printf("   drawn %+12.4e  (%+.2f)", truth(k),
                      sig > 0 ? (truth(k) - last.calibration(k)) / sig : 0.0);
        std::printf("\n");
      }
    }
    if (!out.empty()) {
      std::filesystem::create_directories(out);
      // What is written may be at another point of the body than the IMU (--point).
      const Trajectory t_out = point.isZero() ? Trajectory() : AtBodyPoint(t, point);
      const Trajectory& w = point.isZero() ? t_est : t_out;
      if (!point.isZero())
        std::printf("point       positions written at (%g, %g, %g) m from the IMU (body FRD)\n",
                    point.x(), point.y(), point.z());
      app::WriteOptionsRecord(out + "/options.yaml", name, dataset, w.options);
      WriteEstimateCsv(out + "/estimate.csv", w);
      if (!w.innovations.empty()) WriteInnovationsCsv(out + "/innovations.csv", w);
      if (!w.dense.empty()) WriteDenseCsv(out + "/estimate_dense.csv", w);
      if (!w.online.empty()) WriteEstimateCsv(out + "/estimate_online.csv", w, w.online);
      if (!w.bounds.empty()) WriteBoundCsv(out + "/bound.csv", w);
      if (w.layout.dim() > kErrorStateDim) WriteCalibrationCsv(out + "/calibration.csv", w);
      if (!w.epochs.empty()) {
        // TUM files for evo, in the local level frame at the data set's initial position.
        const earth::Geodetic& origin = d.info.initial.pos;
        std::string note = name + " estimate";
        if (!w.has_attitude) note += "; no attitude estimated: the orientation is the local level";
        char at[96];
        std::snprintf(at, sizeof at, "body point (%g, %g, %g) m FRD from the IMU", point.x(),
                      point.y(), point.z());
        WriteTumFile(out + "/estimate.tum", TumPoses(w.epochs), origin,
                     w.antenna_positions ? "GNSS antenna" : (point.isZero() ? "IMU" : at), note);
        if (!d.truth.empty())
          WriteTumFile(out + "/truth.tum", TumPoses(d.truth), origin, "IMU", "truth");
      }
      if (!w.log.empty()) {
        std::string text;
        for (const std::string& line : w.log) text += line + '\n';
        WriteFileAtomically(out + "/log.txt", text);
      }
    }
    if (!t.bounds.empty()) {
      // A bound, not an estimate: its mean sigmas instead of error metrics.
      Vector15d mean[3] = {Vector15d::Zero(), Vector15d::Zero(), Vector15d::Zero()};
      for (const BoundEpoch& b : t.bounds) {
        mean[0] += b.smoothing;
        mean[1] += b.filtering;
        mean[2] += b.lag;
      }
      std::printf("\nbound (mean 1-sigma over %zu epochs)   north m  east m  down m   yaw deg\n",
                  t.bounds.size());
      const char* names[3] = {"S smoothing", "F filtering", "L lag"};
      for (int i = 0; i < 3; ++i) {
        const Vector15d m = mean[i] / static_cast<double>(t.bounds.size());
        std::printf("  %-34s %7.3f %7.3f %7.3f %9.4f\n", names[i], m(kPos), m(kPos + 1),
                    m(kPos + 2), m(kAtt + 2) * 180.0 / M_PI);
      }
      // Calibration blocks: what the voyage can tell of each term (the bounds at the last epoch,
      // S the whole voyage's) against its prior.
      const BoundEpoch& last = t.bounds.back();
      const std::vector<std::string> cols = CalibrationColumns(t.layout);
      if (!cols.empty() &&
          last.calibration_smoothing.size() == static_cast<Eigen::Index>(cols.size())) {
        SmootherOptions so;
        OptionTable table;
        BindSmootherOptions(&so, &table);
        table.Set(t.options);
        const Eigen::VectorXd prior = CalibrationPrior(t.layout, d.info.imu_unmodelled, so);
        std::printf(
            "\ncalibration bound at t = %s s (1-sigma)        prior        S        F   "
            "     L   S/prior\n",
            FormatTime(last.t).c_str());
        for (std::size_t i = 0; i < cols.size(); ++i) {
          const Eigen::Index k = static_cast<Eigen::Index>(i);
          std::printf("  %-40s %9.3e %9.3e %9.3e %9.3e %6.3f\n", cols[i].c_str(), prior(k),
                      last.calibration_smoothing(k), last.calibration_filtering(k),
                      last.calibration_lag(k), last.calibration_smoothing(k) / prior(k));
        }
      }
    } else if (!d.truth.empty()) {
      const eval::ErrorSeries e = eval::ComputeErrors(t, d);
      if (!out.empty()) eval::WriteErrorCsv(e, out + "/errors.csv");
      std::printf("\n");
      eval::PrintSummaryTable(std::cout, {eval::Summarize(e)});
      // GNSS outages: the largest error inside each and the error at its end (needs the dense
      // output, since a filter has no epochs inside a gap).
      if (d.gnss.size() > 1) {
        std::vector<eval::Outage> outages = eval::FindOutages(
            eval::FixTimes(d.gnss), static_cast<TimeNs>(std::llround(1e9 / d.info.gnss.rate_hz)));
        if (!outages.empty() && t.dense.empty()) {
          std::printf("%zu GNSS outages; run with --dense to score them\n", outages.size());
        } else if (!outages.empty()) {
          eval::ScoreOutages(eval::ComputeDenseErrors(t, d), &outages);
          for (const eval::Outage& o : outages)
            std::printf(
                "outage %8.1f s .. %8.1f s (%6.1f s): max horizontal error %.2f m, at its end %.2f "
                "m\n",
                NsToSeconds(o.start), NsToSeconds(o.end), o.duration_s, o.max_horizontal,
                o.end_horizontal);
        }
      }
    } else {
      std::printf("(no truth in the data set: no error metrics)\n");
    }
    if (!t.innovations.empty())
      std::printf("%s", eval::FormatNisReport(eval::ComputeNis(t.innovations)).c_str());
    if (!drops.empty() && t.epochs.empty()) {
      std::printf("(no estimates to score against the withheld fixes)\n");
    } else if (!drops.empty()) {
      // Scored against the withheld fixes: no truth needed (their own noise is included).
      const std::vector<eval::DropScore> sc =
          eval::ScoreDroppedFixes(t, d, dropped, drops, score_options);
      std::string csv =
          "start_s,length_s,fixes,unscored,missing,max_h_m,rms_h_m,max_3d_m,t_max_s\n";
      for (const eval::DropScore& x : sc) {
        std::printf(
            "withheld GNSS %8.1f s + %5.1f s: %zu fixes, horizontal error max %.3f m (at %.1f "
            "s), RMS %.3f m; 3D max %.3f m%s%s\n",
            NsToSeconds(x.window.start), NsToSeconds(x.window.length), x.fixes, x.max_horizontal,
            NsToSeconds(x.t_max), x.rms_horizontal, x.max_3d,
            x.missing ? (" (" + std::to_string(x.missing) + " fixes without an estimate)").c_str()
                      : "",
            x.unscored
                ? (" (" + std::to_string(x.unscored) + " of other qualities not scored)").c_str()
                : "");
        char row[256];
        std::snprintf(row, sizeof row, "%.9f,%.9f,%zu,%zu,%zu,%.6f,%.6f,%.6f,%.9f\n",
                      NsToSeconds(x.window.start), NsToSeconds(x.window.length), x.fixes,
                      x.unscored, x.missing, x.max_horizontal, x.rms_horizontal, x.max_3d,
                      NsToSeconds(x.t_max));
        csv += row;
      }
      if (!out.empty()) WriteFileAtomically(out + "/dropped.csv", csv);
    }
    if (!out.empty()) std::printf("wrote       %s/\n", out.c_str());
  } catch (const std::exception& e) {
    std::cerr << "seanav-run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
