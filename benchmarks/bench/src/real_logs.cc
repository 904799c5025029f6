#include "seanav/bench/real_logs.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "bench_common.h"
#include "seanav/core/so3.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/dropped.h"
#include "seanav/logs/import.h"
#include "seanav/solvers/estimator.h"

namespace seanav::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Timed {
  Trajectory t;
  json timing;
};

Timed RunTimed(const EstimatorEntry& e, const OptionValues& o, const Dataset& d) {
  const auto est = MakeEstimator(e.name, o);
  const double c0 = ThreadCpuSeconds();
  const auto w0 = std::chrono::steady_clock::now();
  Timed r;
  r.t = est->Run(d);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double span = d.imu.empty() ? 0.0 : NsToSeconds(d.imu.back().t - d.info.initial.t);
  r.timing = {{"wall_s", wall},
              {"cpu_s", ThreadCpuSeconds() - c0},
              {"realtime_factor", wall > 0 ? span / wall : 0.0}};
  return r;
}

// NIS and whiteness per kind, refusals and re-acquisitions: what a real log can say of an
// estimator's own uncertainty.
json Consistency(const Trajectory& t) {
  json j = InnovationSummary(t, true);
  j["log"] = t.log;
  return j;
}

double Yaw(const Eigen::Quaterniond& q) { return so3::EulerFromMatrix(q.toRotationMatrix()).yaw; }

// An epoch of `t` within `tol` of time x (the nearest), or nullptr.
const EstimateEpoch* Near(const std::vector<EstimateEpoch>& e, TimeNs x, TimeNs tol) {
  const auto it = std::lower_bound(e.begin(), e.end(), x,
                                   [](const EstimateEpoch& a, TimeNs v) { return a.t < v; });
  const EstimateEpoch* best = nullptr;
  if (it != e.end() && it->t - x <= tol) best = &*it;
  if (it != e.begin() && x - std::prev(it)->t <= tol &&
      (best == nullptr || x - std::prev(it)->t < best->t - x))
    best = &*std::prev(it);
  return best;
}

}  // namespace

std::pair<double, double> MedianAndWorst(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return {NAN, NAN};
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {median, v.back()};
}

json RunLog(const Suite& suite, std::size_t index, const std::string& out_dir) {
  const LogEntry& L = suite.logs.at(index);
  const auto t0 = std::chrono::steady_clock::now();
  json r;
  r["key"] = "log/" + L.name;
  r["index"] = index;
  r["name"] = L.name;
  r["config"] = L.config;
  r["skipped"] = nullptr;
  r["estimators"] = json::array();
  logs::ImportConfig config = logs::ReadImportConfig(L.config);
  if (!L.log_dir.empty()) config.log_dir = fs::absolute(L.log_dir).string();
  r["log_dir"] =
      fs::path(config.ImuPath()).parent_path().lexically_normal().string();  // where it was looked
  if (const std::vector<std::string> missing = logs::MissingLogFiles(config); !missing.empty()) {
    std::string m;
    for (const std::string& x : missing) m += (m.empty() ? "" : "; ") + x;
    r["skipped"] = "the log is not there (" + m +
                   "); it is not part of seanav: give its folder with the suite's log_dir or "
                   "seanav-bench --log-dir";
    return r;
  }
  // The data set as the estimators would read it from its files (seanav-import, then
  // seanav-run): the files' decimal text rounds some values in the last digit.
  logs::ImportReport rep;
  Dataset d;
  {
    const Dataset imported = logs::ImportLog(config, &rep);
    const fs::path tmp = fs::temp_directory_path() / ("seanav_bench_log_" + UniqueSuffix());
    d = ThroughFiles(imported, tmp);
    fs::remove_all(tmp);
  }
  r["import"] = rep.Lines();
  r["dataset"] = {{"span_s", NsToSeconds(d.imu.back().t - d.info.initial.t)},
                  {"imu_rows", d.imu.size()},
                  {"gnss_fixes", d.gnss.size()},
                  {"gnss_first_s", rep.gnss_first_s},
                  {"gnss_last_s", rep.gnss_last_s},
                  {"platform", PlatformName(d.info.platform)}};
  const std::vector<eval::DropWindow> windows =
      eval::ScheduleDropWindows(L.outages, rep.gnss_first_s, rep.gnss_last_s);
  const eval::DroppedFixes dropped = eval::DropGnss(d.gnss, windows);
  Dataset kept = d;
  kept.gnss = dropped.kept;
  r["schedule"] = {{"start_s", L.outages.start_s},
                   {"length_s", L.outages.length_s},
                   {"spacing_s", L.outages.spacing_s},
                   {"end_margin_s", L.outages.end_margin_s},
                   {"drop_gnss", eval::FormatDropWindows(windows)},
                   {"withheld", dropped.dropped.size()},
                   {"score_quality", L.score_quality}};
  eval::DropScoreOptions score;
  score.qualities = L.score_quality;

  const std::string dir =
      out_dir.empty() ? "" : (fs::path(out_dir) / "runs" / "log" / L.name).string();
  if (!dir.empty()) fs::create_directories(dir);
  std::ostringstream outages_csv;
  outages_csv << "label,outage,start_s,length_s,fixes,unscored,missing,max_h_m,rms_h_m,max_3d_m,"
                 "t_max_s\n";

  json ests = json::array();
  std::map<std::string, std::vector<EstimateEpoch>> full_epochs;
  for (const EstimatorEntry& e : L.estimators) {
    json x;
    x["label"] = e.label;
    x["estimator"] = e.name;
    const OptionValues o = OptionsFor(suite, e);
    // Every fix.
    Timed full = RunTimed(e, o, d);
    x["full"] = Consistency(full.t);
    x["full"]["timing"] = full.timing;
    if (full.t.has_attitude) full_epochs[e.label] = std::move(full.t.epochs);
    // The schedule's fixes withheld, scored on the dense output where there is one.
    OptionValues od = o;
    if (HasOption(e.name, "dense_output")) od.emplace_back("dense_output", "true");
    const Timed out = RunTimed(e, od, kept);
    const std::vector<eval::DropScore> sc =
        eval::ScoreDroppedFixes(out.t, kept, dropped, windows, score);
    json list = json::array();
    std::vector<double> maxima;
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const eval::DropScore& s = sc[i];
      list.push_back({{"start_s", NsToSeconds(s.window.start)},
                      {"length_s", NsToSeconds(s.window.length)},
                      {"fixes", s.fixes},
                      {"unscored", s.unscored},
                      {"missing", s.missing},
                      {"max_h_m", Num(s.max_horizontal)},
                      {"rms_h_m", Num(s.rms_horizontal)},
                      {"max_3d_m", Num(s.max_3d)},
                      {"t_max_s", s.fixes ? json(NsToSeconds(s.t_max)) : json(nullptr)}});
      maxima.push_back(s.max_horizontal);
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s,%zu,%.3f,%.3f,%zu,%zu,%zu,%.6g,%.6g,%.6g,%.3f\n",
                    e.label.c_str(), i + 1, NsToSeconds(s.window.start),
                    NsToSeconds(s.window.length), s.fixes, s.unscored, s.missing, s.max_horizontal,
                    s.rms_horizontal, s.max_3d, s.fixes ? NsToSeconds(s.t_max) : NAN);
      outages_csv << buf;
    }
    const auto [median, worst] = MedianAndWorst(maxima);
    x["outages"] = list;
    x["median_max_h_m"] = Num(median);
    x["worst_max_h_m"] = Num(worst);
    x["outage_log"] = out.t.log;
    x["timing"] = out.timing;
    ests.push_back(x);
  }
  // Yaw against the reference's, at its epochs from yaw_from_s on.
  std::ostringstream yaw_csv;
  yaw_csv << "label,t_s,dyaw_deg\n";
  if (!L.yaw_reference.empty() && full_epochs.count(L.yaw_reference)) {
    const std::vector<EstimateEpoch>& ref = full_epochs[L.yaw_reference];
    TimeNs step = 1;
    if (d.imu.size() > 1)
      step = std::max<TimeNs>(
          1, (d.imu.back().t - d.imu.front().t) / static_cast<TimeNs>(d.imu.size() - 1));
    const TimeNs from = d.info.initial.t + SecondsToNs(L.yaw_from_s);
    for (json& x : ests) {
      const std::string label = x["label"];
      const auto it = full_epochs.find(label);
      if (label == L.yaw_reference || it == full_epochs.end()) {
        x["full"]["yaw_within"] = nullptr;
        continue;
      }
      std::size_t n = 0, within = 0;
      double worst = 0.0;
      for (const EstimateEpoch& a : ref) {
        if (a.t < from) continue;
        const EstimateEpoch* b = Near(it->second, a.t, step);
        if (b == nullptr) continue;
        const double dy = std::remainder(Yaw(b->q_nb) - Yaw(a.q_nb), 2.0 * M_PI) * kRadToDeg;
        ++n;
        within += std::abs(dy) <= L.yaw_within_deg;
        worst = std::max(worst, std::abs(dy));
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s,%.3f,%.4f\n", label.c_str(), NsToSeconds(a.t), dy);
        yaw_csv << buf;
      }
      x["full"]["yaw_within"] = n ? json(static_cast<double>(within) / n) : json(nullptr);
      x["full"]["yaw_compared"] = n;
      x["full"]["yaw_max_abs_deg"] = n ? json(worst) : json(nullptr);
    }
  }
  r["yaw_reference"] = L.yaw_reference.empty() ? json(nullptr)
                                               : json({{"label", L.yaw_reference},
                                                       {"from_s", L.yaw_from_s},
                                                       {"within_deg", L.yaw_within_deg}});
  r["estimators"] = ests;
  if (!dir.empty()) {
    auto write = [&](const std::string& name, const std::string& text) {
      const fs::path p = fs::path(dir) / name;
      std::FILE* f = std::fopen(p.c_str(), "w");
      if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
        throw DataError(p.string() + ": cannot write");
    };
    write("outages.csv", outages_csv.str());
    write("yaw.csv", yaw_csv.str());
  }
  r["timing"] = {
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  return r;
}

}  // namespace seanav::bench
