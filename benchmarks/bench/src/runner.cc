#include "seanav/bench/runner.h"

#include <time.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "bench_common.h"
#include "seanav/bench/sim_version.h"  // generated: SEANAV_SIM_SOURCE_HASH
#include "seanav/core/csv.h"
#include "seanav/core/imu_faults.h"
#include "seanav/core/tum.h"
#include "seanav/core/version.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t Fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Squared 3D position and yaw sigmas of a bound, per epoch time: [S, F, L] x [pos, yaw].
using BoundMap = std::map<TimeNs, std::array<double, 6>>;

// Everything scored of one trajectory, and its errors-over-time CSV.
json Score(const Dataset& d, const Trajectory& t, const std::string& label, const std::string& name,
           const BoundMap* bound, const std::string& bound_kind, const std::string& csv) {
  json r;
  r["label"] = label;
  r["estimator"] = name;
  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  const eval::Summary s = eval::Summarize(e);
  r["epochs"] = e.epochs.size();
  std::vector<double> att;
  double nees[6] = {0, 0, 0, 0, 0, 0};
  std::size_t n_nees[6] = {0, 0, 0, 0, 0, 0};
  double err_pos = 0.0, err_yaw = 0.0, b_pos = 0.0, b_yaw = 0.0;
  std::size_t n_bound = 0;
  const int which = bound_kind == "S" ? 0 : bound_kind == "F" ? 1 : bound_kind == "L" ? 2 : -1;
  std::FILE* f = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (!csv.empty() && !f) throw DataError(csv + ": cannot write");
  if (f)
    std::fprintf(f,
                 "t_s,dn_m,de_m,dd_m,h_m,p3_m,sn_m,se_m,sd_m,dv_m_s,att_deg,yaw_deg,syaw_deg,"
                 "nees_pos,nees_vel,nees_att,nees_bg,nees_ba\n");
  for (std::size_t k = 0; k < e.epochs.size(); ++k) {
    const eval::EpochError& x = e.epochs[k];
    const EstimateEpoch& est = t.epochs[k];  // ComputeErrors keeps the order
    const double a = t.has_attitude ? x.phi_n.norm() * kRadToDeg : NAN;
    att.push_back(a);
    const bool cov = est.has_covariance;
    const double yaw_var = cov && t.has_attitude ? est.P(kAtt + 2, kAtt + 2) : NAN;
    const double v[6] = {x.nees_pos, x.nees_vel, x.nees_att,
                         x.nees_bg,  x.nees_ba,  x.phi_n(2) * x.phi_n(2) / yaw_var};
    for (int i = 0; i < 6; ++i)
      if (std::isfinite(v[i])) {
        nees[i] += v[i];
        ++n_nees[i];
      }
    if (bound && which >= 0) {
      const auto it = bound->find(x.t);
      if (it != bound->end()) {
        err_pos += x.dp_n.squaredNorm();
        err_yaw += x.phi_n(2) * x.phi_n(2);
        b_pos += it->second[static_cast<std::size_t>(which)];
        b_yaw += it->second[static_cast<std::size_t>(3 + which)];
        ++n_bound;
      }
    }
    if (f) {
      auto sd = [&](int i) { return cov ? std::sqrt(est.P(i, i)) : NAN; };
      std::fprintf(f,
                   "%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                   "%.6g,%.6g,%.6g\n",
                   NsToSeconds(x.t), x.dp_n(0), x.dp_n(1), x.dp_n(2), x.horizontal, x.norm3d,
                   sd(kPos), sd(kPos + 1), sd(kPos + 2), t.has_velocity ? x.vel_norm : NAN, a,
                   t.has_attitude ? x.yaw * kRadToDeg : NAN, std::sqrt(yaw_var) * kRadToDeg,
                   x.nees_pos, x.nees_vel, x.nees_att, x.nees_bg, x.nees_ba);
    }
  }
  if (f && std::fclose(f) != 0) throw DataError(csv + ": cannot write");
  const eval::Stats as = eval::ComputeStats(att);
  json m;
  m["pos3d_rms_m"] = Num(s.norm3d.rms);
  m["pos3d_max_m"] = Num(s.norm3d.max);
  m["pos3d_p95_m"] = Num(s.norm3d.p95);
  m["h_rms_m"] = Num(s.horizontal.rms);
  m["h_max_m"] = Num(s.horizontal.max);
  m["h_p95_m"] = Num(s.horizontal.p95);
  m["down_rms_m"] = Num(s.down.rms);
  m["vel_rms_m_s"] = Num(s.vel3d.rms);
  m["vel_max_m_s"] = Num(s.vel3d.max);
  m["vel_p95_m_s"] = Num(s.vel3d.p95);
  m["att_rms_deg"] = Num(as.rms);
  m["att_max_deg"] = Num(as.max);
  m["att_p95_deg"] = Num(as.p95);
  m["roll_rms_deg"] = Num(s.roll.rms * kRadToDeg);
  m["pitch_rms_deg"] = Num(s.pitch.rms * kRadToDeg);
  m["yaw_rms_deg"] = Num(s.yaw.rms * kRadToDeg);
  const char* nees_names[6] = {"nees_pos", "nees_vel", "nees_att",
                               "nees_bg",  "nees_ba",  "nees_yaw"};
  for (int i = 0; i < 6; ++i) m[nees_names[i]] = Num(n_nees[i] ? nees[i] / n_nees[i] : NAN);
  if (n_bound > 0 && b_pos > 0.0 && b_yaw > 0.0) {
    m["rms_over_bound_pos"] = Num(std::sqrt(err_pos / b_pos));
    m["rms_over_bound_yaw"] = Num(std::sqrt(err_yaw / b_yaw));
    r["bound"] = bound_kind;
  }
  // Innovations: NIS per kind, gate rejections, re-acquisitions.
  const json inn = InnovationSummary(t, false);
  m["rejected"] = inn["rejected"];
  m["reacquisitions"] = inn["reacquisitions"];
  for (const json& k : inn["nis"]) m["nis_" + k["kind"].get<std::string>()] = k["mean"];
  r["metrics"] = m;
  r["nis"] = inn["nis"];
  // Outages: the largest horizontal error strictly inside each gap (dense output where the
  // estimator has it, else its epochs).
  json outages = json::array();
  if (d.gnss.size() > 1) {
    std::vector<eval::Outage> o = eval::FindOutages(
        eval::FixTimes(d.gnss), static_cast<TimeNs>(std::llround(1e9 / d.info.gnss.rate_hz)));
    if (!o.empty()) {
      eval::ScoreOutages(t.dense.empty() ? e : eval::ComputeDenseErrors(t, d), &o);
      for (const eval::Outage& x : o)
        outages.push_back({{"start_s", NsToSeconds(x.start)},
                           {"duration_s", x.duration_s},
                           {"max_h_m", Num(x.max_horizontal)},
                           {"end_h_m", Num(x.end_horizontal)}});
    }
  }
  r["outages"] = outages;
  r["log"] = t.log;
  return r;
}

BoundMap BoundOf(const Trajectory& t, const std::string& csv) {
  BoundMap b;
  std::FILE* f = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (!csv.empty() && !f) throw DataError(csv + ": cannot write");
  if (f)
    std::fprintf(f,
                 "t_s,S_n_m,S_e_m,S_d_m,S_yaw_deg,F_n_m,F_e_m,F_d_m,F_yaw_deg,L_n_m,L_e_m,L_d_m,"
                 "L_yaw_deg\n");
  for (const BoundEpoch& e : t.bounds) {
    const Vector15d* s[3] = {&e.smoothing, &e.filtering, &e.lag};
    std::array<double, 6>& a = b[e.t];
    for (int i = 0; i < 3; ++i) {
      a[static_cast<std::size_t>(i)] = s[i]->segment<3>(kPos).squaredNorm();
      a[static_cast<std::size_t>(3 + i)] = (*s[i])(kAtt + 2) * (*s[i])(kAtt + 2);
    }
    if (f) {
      std::fprintf(f, "%.3f", NsToSeconds(e.t));
      for (int i = 0; i < 3; ++i)
        std::fprintf(f, ",%.6g,%.6g,%.6g,%.6g", (*s[i])(kPos), (*s[i])(kPos + 1), (*s[i])(kPos + 2),
                     (*s[i])(kAtt + 2) * kRadToDeg);
      std::fprintf(f, "\n");
    }
  }
  if (f && std::fclose(f) != 0) throw DataError(csv + ": cannot write");
  return b;
}

// The bound's own figures: RMS over the epochs of its horizontal and yaw sigmas, S, F and L.
json BoundFigures(const Trajectory& t) {
  double h[3] = {0, 0, 0}, yaw[3] = {0, 0, 0};
  for (const BoundEpoch& b : t.bounds) {
    const Vector15d* v[3] = {&b.smoothing, &b.filtering, &b.lag};
    for (int i = 0; i < 3; ++i) {
      h[i] += v[i]->segment<2>(kPos).squaredNorm();
      yaw[i] += (*v[i])(kAtt + 2) * (*v[i])(kAtt + 2);
    }
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, t.bounds.size()));
  json j;
  const char* names[3] = {"S", "F", "L"};
  for (int i = 0; i < 3; ++i) {
    j[std::string(names[i]) + "_h_rms_m"] = Num(std::sqrt(h[i] / n));
    j[std::string(names[i]) + "_yaw_rms_deg"] = Num(std::sqrt(yaw[i] / n) * kRadToDeg);
  }
  j["epochs"] = t.bounds.size();
  return j;
}

void WriteTrack(const Dataset& d, const std::vector<std::pair<std::string, Trajectory>>& runs,
                const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw DataError(path + ": cannot write");
  std::fprintf(f, "source,t_s,north_m,east_m,down_m\n");
  const earth::Geodetic& origin = d.info.initial.pos;
  auto row = [&](const std::string& src, TimeNs t, const earth::Geodetic& p) {
    TumPose pose;
    pose.t = t;
    pose.pos = p;
    const TumRow r = ToTum(pose, origin);
    std::fprintf(f, "%s,%.3f,%.4f,%.4f,%.4f\n", src.c_str(), r.t, r.p(0), r.p(1), r.p(2));
  };
  for (const TruthRecord& x : d.truth) row("truth", x.t, x.pos);
  for (const GnssFix& x : d.gnss) row("gnss_fix", x.t, x.pos);
  for (const auto& [label, t] : runs)
    for (const EstimateEpoch& x : t.epochs) row(label, x.t, x.pos);
  if (std::fclose(f) != 0) throw DataError(path + ": cannot write");
}

}  // namespace

std::string SimulatorVersion() { return std::string(Version()) + "+" + SEANAV_SIM_SOURCE_HASH; }

std::string DatasetHash(const Run& run, double truth_rate_hz) {
  std::uint64_t h = Fnv1a(ReadFile(run.scenario_file));
  h = Fnv1a("\ngrade=" + run.grade + "\nmodel=" + run.model + "\nseed=" + std::to_string(run.seed) +
                "\ntruth_rate_hz=" + FormatDouble(truth_rate_hz) +
                "\nsimulator=" + SimulatorVersion(),
            h);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Dataset RunDataset(const Run& run, double truth_rate_hz, const DatasetCache& cache, bool* cached) {
  const std::string hash = DatasetHash(run, truth_rate_hz);
  const fs::path entry = cache.dir.empty() ? fs::path() : fs::path(cache.dir) / hash;
  if (!cache.dir.empty() && fs::is_regular_file(entry / "dataset.yaml")) {
    if (cached) *cached = true;
    return ReadDataset(entry.string());
  }
  if (cached) *cached = false;
  sim::SimulationOptions so;
  so.imu_grade = run.grade;
  so.model = run.model;
  so.seed = run.seed;
  so.truth_rate_hz = truth_rate_hz;
  const Dataset simulated = sim::Simulate(sim::LoadScenario(run.scenario_file), so);
  // The estimators always see the data set as read from its files, as seanav-run would: the
  // files' decimal text rounds some values in the last digit, so a run reads the same numbers
  // whether its data set came from the cache or was just simulated. Written beside its place and
  // renamed, so a crash or a parallel writer leaves no partial entry.
  const fs::path tmp = (cache.dir.empty() ? fs::temp_directory_path() : fs::path(cache.dir)) /
                       (hash + ".tmp." + UniqueSuffix());
  fs::create_directories(tmp);
  Dataset d = ThroughFiles(simulated, tmp);
  std::error_code ec;
  if (!cache.dir.empty()) fs::rename(tmp, entry, ec);
  if (cache.dir.empty() || ec) fs::remove_all(tmp);  // no cache, or another run stored it first
  return d;
}

std::string BoundFor(const std::string& estimator, bool online) {
  if (estimator == "ins" || estimator == "gnss") return "";
  if (online) return "F";
  if (estimator == "batch" || estimator == "rts") return "S";
  if (estimator == "window") return "L";
  return "F";
}

json RunOne(const Suite& suite, const Run& run, const DatasetCache& cache,
            const std::string& out_dir) {
  const Block& block = suite.blocks.at(run.block);
  json r;
  r["key"] = run.Key();
  r["index"] = run.index;
  r["scenario"] = run.scenario;
  r["grade"] = run.grade;
  r["model"] = run.model;
  r["seed"] = run.seed;
  json timing;
  const auto t0 = std::chrono::steady_clock::now();
  bool cached = false;
  const Dataset d = RunDataset(run, suite.truth_rate_hz, cache, &cached);
  timing["dataset_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timing["dataset_cached"] = cached;
  const double span = d.imu.empty() ? 0.0 : NsToSeconds(d.imu.back().t - d.info.initial.t);
  r["dataset"] = {{"hash", DatasetHash(run, suite.truth_rate_hz)},
                  {"span_s", span},
                  {"imu_rows", d.imu.size()},
                  {"gnss_fixes", d.gnss.size()}};
  // The IMU faults found in the rows (core/imu_faults.h), counted by kind.
  const ImuFaultReport faults = DetectImuFaults(d.imu, d.info.initial.t);
  r["dataset"]["imu_faults"] = {{"gaps", faults.Count(ImuFaultType::kGap)},
                                {"saturated", faults.Count(ImuFaultType::kSaturated)},
                                {"stuck", faults.Count(ImuFaultType::kStuck)}};
  const std::string dir = out_dir.empty() ? "" : (fs::path(out_dir) / "runs" / run.Key()).string();
  if (!dir.empty()) fs::create_directories(dir);
  const bool has_outages =
      d.gnss.size() > 1 &&
      !eval::FindOutages(eval::FixTimes(d.gnss),
                         static_cast<TimeNs>(std::llround(1e9 / d.info.gnss.rate_hz)))
           .empty();
  BoundMap bound;
  const bool with_bound = block.bound && run.model == "matched";
  if (with_bound) {
    const double c0 = ThreadCpuSeconds();
    const auto w0 = std::chrono::steady_clock::now();
    EstimatorEntry crlb{"crlb", "crlb", {}};
    const Trajectory t = MakeEstimator("crlb", OptionsFor(suite, crlb))->Run(d);
    bound = BoundOf(t, dir.empty() ? "" : dir + "/bound.csv");
    r["bound"] = BoundFigures(t);
    timing["crlb"] = {
        {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count()},
        {"cpu_s", ThreadCpuSeconds() - c0}};
  } else {
    r["bound"] = nullptr;
  }
  // A window of another length is compared with the lag bound of its own lag: crlb is run
  // again, once per other `window` value (the rest of the bound is the true model's, whatever
  // an ablation assumes).
  std::map<std::string, BoundMap> lag_bounds;
  auto bound_for = [&](const EstimatorEntry& e, const OptionValues& o) -> const BoundMap* {
    if (!with_bound) return nullptr;
    if (e.name != "window") return &bound;
    std::string lag;
    for (const auto& kv : o)
      if (kv.first == "window") lag = kv.second;
    if (lag.empty()) return &bound;
    auto it = lag_bounds.find(lag);
    if (it == lag_bounds.end()) {
      EstimatorEntry crlb{"crlb", "crlb", {{"window", lag}}};
      const Trajectory t = MakeEstimator("crlb", OptionsFor(suite, crlb))->Run(d);
      it = lag_bounds.emplace(lag, BoundOf(t, "")).first;
    }
    return &it->second;
  };
  json ests = json::array();
  std::vector<std::pair<std::string, Trajectory>> tracks;
  const bool track = !dir.empty() && run.seed == block.first_seed;
  for (const EstimatorEntry& e : block.estimators) {
    OptionValues o = OptionsFor(suite, e);
    const BoundMap* own_bound = bound_for(e, o);
    if (has_outages && HasOption(e.name, "dense_output")) o.emplace_back("dense_output", "true");
    const auto est = MakeEstimator(e.name, o);
    const double c0 = ThreadCpuSeconds();
    const auto w0 = std::chrono::steady_clock::now();
    Trajectory t = est->Run(d);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    const double cpu = ThreadCpuSeconds() - c0;
    const std::string kind = BoundFor(e.name, false);
    json x = Score(d, t, e.label, e.name, own_bound, kind,
                   dir.empty() ? "" : dir + "/" + e.label + ".csv");
    x["timing"] = {
        {"wall_s", wall}, {"cpu_s", cpu}, {"realtime_factor", wall > 0 ? span / wall : 0.0}};
    ests.push_back(x);
    t.dense.clear();  // scored; the online copy below and the track need only the epochs
    t.dense.shrink_to_fit();
    if (!t.online.empty()) {
      Trajectory online = t;
      online.epochs = t.online;
      json y =
          Score(d, online, e.label + "/online", e.name, with_bound ? &bound : nullptr,  // F: no lag
                BoundFor(e.name, true), dir.empty() ? "" : dir + "/" + e.label + ".online.csv");
      y["timing"] = x["timing"];
      ests.push_back(y);
    }
    if (track) tracks.emplace_back(e.label, std::move(t));
  }
  r["estimators"] = ests;
  if (track) WriteTrack(d, tracks, dir + "/track.csv");
  timing["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r["timing"] = timing;
  return r;
}

}  // namespace seanav::bench
