#include "seanav/bench/results.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bench_common.h"
#include "seanav/eval/consistency.h"

namespace seanav::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Get(const json& j) { return j.is_number() ? j.get<double>() : NAN; }
json StatJson(const Stat& s) {
  return {
      {"n", s.n}, {"mean", Num(s.mean)}, {"se", Num(s.se)}, {"lo", Num(s.lo)}, {"hi", Num(s.hi)}};
}
Stat StatFrom(const json& j) {
  Stat s;
  s.n = j.value("n", std::size_t{0});
  s.mean = Get(j["mean"]);
  s.se = Get(j["se"]);
  s.lo = Get(j["lo"]);
  s.hi = Get(j["hi"]);
  return s;
}

// The metrics the tables show, in their order, with their headings.
struct Column {
  const char* metric;
  const char* heading;
  const char* format;
};
const Column kAccuracy[] = {
    {"pos3d_rms_m", "pos_rms_m", "%.3f"},   {"pos3d_max_m", "pos_max_m", "%.2f"},
    {"pos3d_p95_m", "pos_p95_m", "%.3f"},   {"vel_rms_m_s", "vel_rms_m_s", "%.4f"},
    {"vel_max_m_s", "vel_max", "%.3f"},     {"vel_p95_m_s", "vel_p95", "%.4f"},
    {"att_rms_deg", "att_rms_deg", "%.3f"}, {"att_max_deg", "att_max", "%.3f"},
    {"att_p95_deg", "att_p95", "%.3f"},     {"yaw_rms_deg", "yaw_rms_deg", "%.3f"},
};

std::string Fmt(const char* format, double x) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string Pad(const std::string& s, std::size_t w, bool left = false) {
  if (s.size() >= w) return s;
  return left ? s + std::string(w - s.size(), ' ') : std::string(w - s.size(), ' ') + s;
}

// "mean [lo, hi]" of a metric's Stat, or "mean" with one seed.
std::string WithInterval(const json& stat, const char* format) {
  const Stat s = StatFrom(stat);
  if (s.n == 0) return "-";
  if (s.n < 2 || !std::isfinite(s.lo)) return Fmt(format, s.mean);
  return Fmt(format, s.mean) + " [" + Fmt(format, s.lo) + ", " + Fmt(format, s.hi) + "]";
}
std::string WithSe(const json& stat, const char* format) {
  const Stat s = StatFrom(stat);
  if (s.n == 0) return "-";
  if (s.n < 2 || !std::isfinite(s.se)) return Fmt(format, s.mean);
  return Fmt(format, s.mean) + " +- " + Fmt(format, s.se);
}

// ---- Real logs (results["logs"]) ----

// A table as text columns: rendered padded for the terminal or as Markdown for report.md.
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  std::string Text() const {
    std::vector<std::size_t> w(head.size(), 0);
    for (std::size_t c = 0; c < head.size(); ++c) w[c] = head[c].size();
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
    std::ostringstream o;
    for (std::size_t c = 0; c < head.size(); ++c)
      o << (c ? "  " : "") << Pad(head[c], w[c], c == 0);
    o << "\n";
    for (const auto& r : rows) {
      for (std::size_t c = 0; c < r.size(); ++c) o << (c ? "  " : "") << Pad(r[c], w[c], c == 0);
      o << "\n";
    }
    return o.str();
  }
  std::string Markdown() const {
    std::ostringstream o;
    o << "|";
    for (const std::string& h : head) o << " " << h << " |";
    o << "\n|---|";
    for (std::size_t c = 1; c < head.size(); ++c) o << "---:|";
    o << "\n";
    for (const auto& r : rows) {
      o << "|";
      for (const std::string& x : r) o << " " << x << " |";
      o << "\n";
    }
    return o.str();
  }
};

std::string LogHeading(const json& L) {
  std::ostringstream o;
  o << "real log " << L["name"].get<std::string>();
  if (!L["skipped"].is_null()) return o.str() + ": skipped, " + L["skipped"].get<std::string>();
  const json& S = L["schedule"];
  const json& D = L["dataset"];
  o << ": " << Fmt("%.0f", Get(D["span_s"])) << " s, " << D["gnss_fixes"].get<std::size_t>()
    << " fixes (" << D["platform"].get<std::string>() << "); "
    << L["estimators"][0]["outages"].size() << " outages of " << Fmt("%g", Get(S["length_s"]))
    << " s every " << Fmt("%g", Get(S["spacing_s"])) << " s from " << Fmt("%g", Get(S["start_s"]))
    << " s after the first fix to " << Fmt("%g", Get(S["end_margin_s"])) << " s before the last ("
    << S["withheld"].get<std::size_t>() << " fixes withheld), scored on ";
  if (S["score_quality"].empty()) {
    o << "every withheld fix";
  } else {
    o << "the withheld fixes of quality";
    for (const json& q : S["score_quality"]) o << " " << q.get<int>();
  }
  return o.str();
}

// Per outage: the largest horizontal error against the withheld fixes; then median and worst.
Table LogOutageTable(const json& L) {
  Table t;
  t.head = {"estimator"};
  const json& first = L["estimators"][0]["outages"];
  for (std::size_t i = 0; i < first.size(); ++i)
    t.head.push_back(Fmt("%.0f s", Get(first[i]["start_s"])));
  t.head.push_back("median");
  t.head.push_back("worst");
  for (const json& E : L["estimators"]) {
    std::vector<std::string> r{E["label"].get<std::string>()};
    for (const json& x : E["outages"]) r.push_back(Fmt("%.2f", Get(x["max_h_m"])));
    r.push_back(Fmt("%.2f", Get(E["median_max_h_m"])));
    r.push_back(Fmt("%.2f", Get(E["worst_max_h_m"])));
    t.rows.push_back(r);
  }
  return t;
}

// With every fix: refusals, re-acquisitions, NIS mean and whiteness per kind, yaw agreement.
Table LogConsistencyTable(const json& L) {
  std::vector<std::string> kinds;
  for (const json& E : L["estimators"])
    for (const json& k : E["full"]["nis"]) {
      const std::string n = k["kind"];
      if (std::find(kinds.begin(), kinds.end(), n) == kinds.end()) kinds.push_back(n);
    }
  Table t;
  t.head = {"estimator", "refused", "re-acq"};
  for (const std::string& k : kinds) t.head.push_back("NIS " + k + " (white)");
  const bool yaw = L["yaw_reference"].is_object();
  if (yaw)
    t.head.push_back("yaw within " + Fmt("%g", Get(L["yaw_reference"]["within_deg"])) + " deg of " +
                     L["yaw_reference"]["label"].get<std::string>() + " from " +
                     Fmt("%g", Get(L["yaw_reference"]["from_s"])) + " s");
  for (const json& E : L["estimators"]) {
    const json& F = E["full"];
    std::vector<std::string> r{E["label"].get<std::string>(),
                               std::to_string(F["rejected"].get<std::size_t>()),
                               std::to_string(F["reacquisitions"].get<std::size_t>())};
    for (const std::string& k : kinds) {
      std::string cell = "-";
      for (const json& n : F["nis"])
        if (n["kind"] == k)
          cell = Fmt("%.2f", Get(n["mean"])) + " (" + Fmt("%.0f%%", 100.0 * Get(n["white_frac"])) +
                 ")";
      r.push_back(cell);
    }
    if (yaw)
      r.push_back(F.contains("yaw_within") && F["yaw_within"].is_number()
                      ? Fmt("%.1f%%", 100.0 * Get(F["yaw_within"]))
                      : "-");
    t.rows.push_back(r);
  }
  return t;
}

}  // namespace

Stat ComputeStat(const std::vector<double>& values) {
  Stat s;
  double sum = 0.0;
  for (double x : values)
    if (std::isfinite(x)) {
      sum += x;
      ++s.n;
    }
  if (s.n == 0) {
    s.mean = s.se = s.lo = s.hi = NAN;
    return s;
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) {
    s.se = s.lo = s.hi = NAN;
    return s;
  }
  double ss = 0.0;
  for (double x : values)
    if (std::isfinite(x)) ss += (x - s.mean) * (x - s.mean);
  s.se = std::sqrt(ss / static_cast<double>(s.n - 1) / static_cast<double>(s.n));
  const boost::math::students_t t(static_cast<double>(s.n - 1));
  const double q = boost::math::quantile(t, 0.975);
  s.lo = s.mean - q * s.se;
  s.hi = s.mean + q * s.se;
  return s;
}

void Aggregate(json* results) {
  json& R = *results;
  // Groups in the order of their first run; labels in the order of their first appearance.
  std::vector<std::string> groups;
  std::map<std::string, std::vector<const json*>> runs_of;
  for (const json& run : R["runs"]) {
    const std::string g = run["scenario"].get<std::string>() + "/" +
                          run["grade"].get<std::string>() + "/" + run["model"].get<std::string>();
    if (!runs_of.count(g)) groups.push_back(g);
    runs_of[g].push_back(&run);
  }
  json agg = json::array();
  for (const std::string& g : groups) {
    const std::vector<const json*>& runs = runs_of[g];
    json G;
    G["group"] = g;
    G["scenario"] = (*runs[0])["scenario"];
    G["grade"] = (*runs[0])["grade"];
    G["model"] = (*runs[0])["model"];
    json seeds = json::array();
    for (const json* r : runs) seeds.push_back((*r)["seed"]);
    G["seeds"] = seeds;
    const int n_runs = static_cast<int>(runs.size());
    const eval::Interval nees3 = eval::ChiSquareAverageBounds(3, n_runs, 0.95);
    const eval::Interval nees1 = eval::ChiSquareAverageBounds(1, n_runs, 0.95);
    G["nees_interval_3dof"] = {nees3.lo, nees3.hi};
    G["nees_interval_1dof"] = {nees1.lo, nees1.hi};
    std::vector<std::string> labels;
    std::map<std::string, std::vector<const json*>> of;
    for (const json* r : runs)
      for (const json& e : (*r)["estimators"]) {
        const std::string l = e["label"];
        if (!of.count(l)) labels.push_back(l);
        of[l].push_back(&e);
      }
    // The bound's own figures.
    std::map<std::string, std::vector<double>> bound_values;
    for (const json* r : runs)
      if ((*r)["bound"].is_object())
        for (const auto& [k, v] : (*r)["bound"].items())
          if (k != "epochs") bound_values[k].push_back(Get(v));
    if (!bound_values.empty()) {
      json b;
      for (const auto& [k, v] : bound_values) b[k] = StatJson(ComputeStat(v));
      G["bound"] = b;
    } else {
      G["bound"] = nullptr;
    }
    json ests = json::array();
    for (const std::string& l : labels) {
      const std::vector<const json*>& es = of[l];
      json E;
      E["label"] = l;
      E["estimator"] = (*es[0])["estimator"];
      E["bound"] = es[0]->value("bound", std::string());
      std::vector<std::string> names;
      std::map<std::string, std::vector<double>> values;
      for (const json* e : es)
        for (const auto& [k, v] : (*e)["metrics"].items()) {
          if (!values.count(k)) names.push_back(k);
          values[k].push_back(Get(v));
        }
      json M;
      for (const std::string& k : names) M[k] = StatJson(ComputeStat(values[k]));
      E["metrics"] = M;
      // Outages: the same windows in every seed of a scenario; matched by their order.
      json O = json::array();
      const json& first = (*es[0])["outages"];
      for (std::size_t i = 0; i < first.size(); ++i) {
        std::vector<double> mx, end;
        for (const json* e : es)
          if ((*e)["outages"].size() > i) {
            mx.push_back(Get((*e)["outages"][i]["max_h_m"]));
            end.push_back(Get((*e)["outages"][i]["end_h_m"]));
          }
        O.push_back({{"start_s", first[i]["start_s"]},
                     {"duration_s", first[i]["duration_s"]},
                     {"max_h_m", StatJson(ComputeStat(mx))},
                     {"end_h_m", StatJson(ComputeStat(end))}});
      }
      E["outages"] = O;
      std::vector<double> wall, cpu, rt;
      for (const json* e : es) {
        wall.push_back(Get((*e)["timing"]["wall_s"]));
        cpu.push_back(Get((*e)["timing"]["cpu_s"]));
        rt.push_back(Get((*e)["timing"]["realtime_factor"]));
      }
      E["timing"] = {{"wall_s", StatJson(ComputeStat(wall))},
                     {"cpu_s", StatJson(ComputeStat(cpu))},
                     {"realtime_factor", StatJson(ComputeStat(rt))}};
      ests.push_back(E);
    }
    G["estimators"] = ests;
    agg.push_back(G);
  }
  R["aggregate"] = agg;
}

std::string FormatTables(const json& R) {
  std::ostringstream o;
  for (const json& G : R["aggregate"]) {
    const json& seeds = G["seeds"];
    std::size_t lw = 16;  // the label column: as wide as the longest label
    for (const json& E : G["estimators"])
      lw = std::max(lw, E["label"].get<std::string>().size() + 1);
    o << "== " << G["group"].get<std::string>() << ": " << seeds.size() << " seed"
      << (seeds.size() == 1 ? "" : "s") << " (" << seeds.front() << ".." << seeds.back()
      << "), mean over seeds\n";
    // Accuracy.
    o << Pad("estimator", lw, true);
    for (const Column& c : kAccuracy) o << " " << Pad(c.heading, 11);
    o << "\n";
    for (const json& E : G["estimators"]) {
      o << Pad(E["label"].get<std::string>(), lw, true);
      for (const Column& c : kAccuracy) {
        const json& m = E["metrics"];
        o << " " << Pad(m.contains(c.metric) ? Fmt(c.format, Get(m[c.metric]["mean"])) : "-", 11);
      }
      o << "\n";
    }
    // Consistency and the bound.
    o << "\n"
      << Pad("estimator", lw, true) << " " << Pad("nees_pos [95%]", 19) << " "
      << Pad("nees_vel [95%]", 19) << " " << Pad("nees_att [95%]", 19) << " "
      << Pad("nis_gnss_pos", 12) << " " << Pad("rejected", 8) << "  "
      << Pad("rms/bound pos [95% interval]", 30) << "  " << Pad("rms/bound yaw", 13) << "\n";
    for (const json& E : G["estimators"]) {
      const json& m = E["metrics"];
      auto mean = [&](const char* k, const char* f) {
        return m.contains(k) ? Fmt(f, Get(m[k]["mean"])) : std::string("-");
      };
      std::string ratio = "-", yaw = "-";
      if (m.contains("rms_over_bound_pos")) {
        ratio = E["bound"].get<std::string>() + " " + WithInterval(m["rms_over_bound_pos"], "%.3f");
        yaw = Fmt("%.3f", Get(m["rms_over_bound_yaw"]["mean"]));
      }
      auto iv = [&](const char* k) {
        return m.contains(k) ? WithInterval(m[k], "%.2f") : std::string("-");
      };
      o << Pad(E["label"].get<std::string>(), lw, true) << " " << Pad(iv("nees_pos"), 19) << " "
        << Pad(iv("nees_vel"), 19) << " " << Pad(iv("nees_att"), 19) << " "
        << Pad(mean("nis_gnss_position", "%.2f"), 12) << " " << Pad(mean("rejected", "%.1f"), 8)
        << "  " << Pad(ratio, 30) << "  " << Pad(yaw, 13) << "\n";
    }
    // Outages.
    bool any_outage = false;
    for (const json& E : G["estimators"]) any_outage = any_outage || !E["outages"].empty();
    if (any_outage) {
      const json& first = G["estimators"][0]["outages"];
      o << "\n" << Pad("max horizontal error in outage (m)", 36, true);
      o << "\n" << Pad("estimator", lw, true);
      for (const json& x : first)
        o << " "
          << Pad(Fmt("%.0f s", Get(x["duration_s"])) + " @" + Fmt("%.0f", Get(x["start_s"])), 14);
      o << "\n";
      for (const json& E : G["estimators"]) {
        o << Pad(E["label"].get<std::string>(), lw, true);
        for (const json& x : E["outages"])
          o << " " << Pad(Fmt("%.2f", Get(x["max_h_m"]["mean"])), 14);
        o << "\n";
      }
    }
    o << "\n";
  }
  if (R.contains("logs"))
    for (const json& L : R["logs"]) {
      o << "== " << LogHeading(L) << "\n";
      if (!L["skipped"].is_null() || L["estimators"].empty()) {
        o << "\n";
        continue;
      }
      o << "max horizontal error in each outage (m), by its start (s)\n"
        << LogOutageTable(L).Text() << "\nwith every fix: gate refusals, re-acquisitions, NIS "
        << "mean per kind (share of autocorrelation lags inside the white band)\n"
        << LogConsistencyTable(L).Text() << "\n";
    }
  // Time, last.
  o << "time per run, mean over seeds (each run single-threaded; x real time = voyage span / "
       "wall)\n"
    << Pad("group", 36, true) << " " << Pad("estimator", 24, true) << " " << Pad("wall_s", 9) << " "
    << Pad("cpu_s", 9) << " " << Pad("x_real_time", 12) << "\n";
  for (const json& G : R["aggregate"])
    for (const json& E : G["estimators"]) {
      if (E["label"].get<std::string>().find("/online") != std::string::npos) continue;
      o << Pad(G["group"].get<std::string>(), 36, true) << " "
        << Pad(E["label"].get<std::string>(), 24, true) << " "
        << Pad(Fmt("%.3f", Get(E["timing"]["wall_s"]["mean"])), 9) << " "
        << Pad(Fmt("%.3f", Get(E["timing"]["cpu_s"]["mean"])), 9) << " "
        << Pad(Fmt("%.0f", Get(E["timing"]["realtime_factor"]["mean"])), 12) << "\n";
    }
  if (R.contains("logs"))
    for (const json& L : R["logs"])
      for (const json& E : L["estimators"])
        o << Pad(L["key"].get<std::string>(), 36, true) << " "
          << Pad(E["label"].get<std::string>(), 24, true) << " "
          << Pad(Fmt("%.3f", Get(E["timing"]["wall_s"])), 9) << " "
          << Pad(Fmt("%.3f", Get(E["timing"]["cpu_s"])), 9) << " "
          << Pad(Fmt("%.0f", Get(E["timing"]["realtime_factor"])), 12) << "\n";
  return o.str();
}

std::string FormatReport(const json& R, const std::vector<std::string>& figures) {
  std::ostringstream o;
  const json& S = R["suite"];
  o << "# seanav-bench: " << S["name"].get<std::string>() << "\n\n";
  if (!S["description"].get<std::string>().empty())
    o << S["description"].get<std::string>() << "\n\n";
  o << "Versions: " << R["versions"]["seanav"].get<std::string>() << ", simulator "
    << R["versions"]["simulator"].get<std::string>() << ". Suite file `"
    << S["file"].get<std::string>() << "`; " << R["runs"].size() << " simulated runs"
    << (R.contains("logs") ? ", " + std::to_string(R["logs"].size()) + " real logs" : std::string())
    << ". Every figure is the mean over seeds +- its standard error, or with its 95% "
       "interval [lo, hi] (Student's t over seeds). Errors are true minus estimate; position "
       "in m, velocity in m/s, attitude in degrees (the angle of the rotation error). NEES is "
       "3 for a consistent 3-dof block; RMS over bound is the 3D position RMS over the "
       "Cramer-Rao bound's (S smoothing, F filtering, L lag), 1 for an efficient estimator.\n\n";
  for (const json& G : R["aggregate"]) {
    const json& seeds = G["seeds"];
    o << "## " << G["group"].get<std::string>() << "\n\n"
      << seeds.size() << " seeds (" << seeds.front() << ".." << seeds.back() << ").";
    if (G["bound"].is_object())
      o << " Bound sigmas (RMS over epochs, mean over seeds): horizontal S "
        << Fmt("%.3f", Get(G["bound"]["S_h_rms_m"]["mean"])) << " m, F "
        << Fmt("%.3f", Get(G["bound"]["F_h_rms_m"]["mean"])) << " m, L "
        << Fmt("%.3f", Get(G["bound"]["L_h_rms_m"]["mean"])) << " m; yaw S "
        << Fmt("%.3f", Get(G["bound"]["S_yaw_rms_deg"]["mean"])) << " deg.";
    o << "\n\n| estimator |";
    for (const Column& c : kAccuracy) o << " " << c.heading << " |";
    o << "\n|---|";
    for (std::size_t i = 0; i < std::size(kAccuracy); ++i) o << "---:|";
    o << "\n";
    for (const json& E : G["estimators"]) {
      o << "| " << E["label"].get<std::string>() << " |";
      for (const Column& c : kAccuracy)
        o << " "
          << (E["metrics"].contains(c.metric) ? WithSe(E["metrics"][c.metric], c.format) : "-")
          << " |";
      o << "\n";
    }
    const json& ni = G["nees_interval_3dof"];
    o << "\nConsistency (95% intervals over seeds; an N-run average NEES of 3 dof lies in ["
      << Fmt("%.2f", Get(ni[0])) << ", " << Fmt("%.2f", Get(ni[1]))
      << "] epoch by epoch, shown in the NEES figure):\n\n"
      << "| estimator | NEES pos | NEES vel | NEES att | NEES yaw | NIS gnss_position | rejected | "
         "RMS/bound pos | RMS/bound yaw |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const json& E : G["estimators"]) {
      const json& m = E["metrics"];
      auto iv = [&](const char* k, const char* f) {
        return m.contains(k) ? WithInterval(m[k], f) : std::string("-");
      };
      const std::string b = E["bound"].get<std::string>();
      o << "| " << E["label"].get<std::string>() << " | " << iv("nees_pos", "%.2f") << " | "
        << iv("nees_vel", "%.2f") << " | " << iv("nees_att", "%.2f") << " | "
        << iv("nees_yaw", "%.2f") << " | " << iv("nis_gnss_position", "%.2f") << " | "
        << iv("rejected", "%.1f") << " | "
        << (m.contains("rms_over_bound_pos") ? b + " " + iv("rms_over_bound_pos", "%.3f") : "-")
        << " | "
        << (m.contains("rms_over_bound_yaw") ? b + " " + iv("rms_over_bound_yaw", "%.3f") : "-")
        << " |\n";
    }
    bool any_outage = false;
    for (const json& E : G["estimators"]) any_outage = any_outage || !E["outages"].empty();
    if (any_outage) {
      o << "\nLargest horizontal error inside each GNSS outage (m; mean +- standard error):\n\n"
        << "| estimator |";
      for (const json& x : G["estimators"][0]["outages"])
        o << " " << Fmt("%.0f", Get(x["duration_s"])) << " s at " << Fmt("%.0f", Get(x["start_s"]))
          << " s |";
      o << "\n|---|";
      for (std::size_t i = 0; i < G["estimators"][0]["outages"].size(); ++i) o << "---:|";
      o << "\n";
      for (const json& E : G["estimators"]) {
        o << "| " << E["label"].get<std::string>() << " |";
        for (const json& x : E["outages"]) o << " " << WithSe(x["max_h_m"], "%.2f") << " |";
        o << "\n";
      }
    }
    o << "\n";
  }
  if (R.contains("logs"))
    for (const json& L : R["logs"]) {
      o << "## Real log " << L["name"].get<std::string>() << "\n\n";
      std::string h = LogHeading(L);
      h = h.substr(h.find(':') + 2);
      h[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(h[0])));
      o << h << ". Import config `" << L["config"].get<std::string>() << "`.\n\n";
      if (!L["skipped"].is_null() || L["estimators"].empty()) continue;
      o << "One log: a case, not a rate. Largest horizontal error in each outage (m), by the "
           "outage's start (s on the data set's time base), against the withheld fixes (their "
           "own error included); the smoothers and `window` on their dense output:\n\n"
        << LogOutageTable(L).Markdown()
        << "\nWith every fix: updates refused by the gate, re-acquisitions, the NIS mean per "
           "measurement kind (its dimension if consistent) with the share of autocorrelation "
           "lags inside the white band:\n\n"
        << LogConsistencyTable(L).Markdown() << "\n";
    }
  if (!figures.empty()) {
    o << "## Figures\n\n";
    for (const std::string& f : figures) o << "![" << f << "](figures/" << f << ")\n\n";
  }
  o << "## Time\n\nPer run, mean over seeds: wall and CPU seconds, and the real-time factor "
       "(the voyage's span over the wall time). Each run is single-threaded.\n\n"
    << "| group | estimator | wall s | CPU s | x real time |\n|---|---|---:|---:|---:|\n";
  for (const json& G : R["aggregate"])
    for (const json& E : G["estimators"]) {
      if (E["label"].get<std::string>().find("/online") != std::string::npos) continue;
      o << "| " << G["group"].get<std::string>() << " | " << E["label"].get<std::string>() << " | "
        << WithSe(E["timing"]["wall_s"], "%.3f") << " | " << WithSe(E["timing"]["cpu_s"], "%.3f")
        << " | " << Fmt("%.0f", Get(E["timing"]["realtime_factor"]["mean"])) << " |\n";
    }
  if (R.contains("logs"))
    for (const json& L : R["logs"])
      for (const json& E : L["estimators"])
        o << "| " << L["key"].get<std::string>() << " | " << E["label"].get<std::string>()
          << " (withheld fixes) | " << Fmt("%.3f", Get(E["timing"]["wall_s"])) << " | "
          << Fmt("%.3f", Get(E["timing"]["cpu_s"])) << " | "
          << Fmt("%.0f", Get(E["timing"]["realtime_factor"])) << " |\n";
  if (R.contains("timing") && R["timing"].contains("wall_s"))
    o << "\nWhole suite: " << Fmt("%.1f", Get(R["timing"]["wall_s"])) << " s wall, "
      << Fmt("%.1f", Get(R["timing"]["cpu_s"])) << " s CPU"
      << (R["timing"].contains("jobs")
              ? ", " + std::to_string(R["timing"]["jobs"].get<int>()) + " jobs"
              : "")
      << ".\n";
  return o.str();
}

json WithoutTiming(const json& j) {
  if (j.is_object()) {
    json o = json::object();
    for (const auto& [k, v] : j.items())
      if (k != "timing") o[k] = WithoutTiming(v);
    return o;
  }
  if (j.is_array()) {
    json a = json::array();
    for (const json& v : j) a.push_back(WithoutTiming(v));
    return a;
  }
  return j;
}

json Merge(const std::vector<json>& shards) {
  if (shards.empty()) throw std::invalid_argument("merge: no results given");
  const json& first = shards[0];
  if (!first["shard"].is_object())
    throw std::invalid_argument("merge: the first results are not a shard (no --shard I/N)");
  const int count = first["shard"]["count"];
  std::set<int> seen;
  std::map<std::size_t, json> runs, logs;
  double wall = 0.0, cpu = 0.0;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const json& s = shards[i];
    const std::string which = "results " + std::to_string(i + 1);
    if (!s["shard"].is_object()) throw std::invalid_argument("merge: " + which + " is not a shard");
    if (s["suite"]["text"] != first["suite"]["text"])
      throw std::invalid_argument("merge: " + which + " ran another suite (its text differs)");
    if (s["shard"]["count"] != count)
      throw std::invalid_argument("merge: " + which + " is a shard of " +
                                  std::to_string(s["shard"]["count"].get<int>()) + ", not of " +
                                  std::to_string(count));
    if (s["versions"] != first["versions"])
      throw std::invalid_argument("merge: " + which + " was made by other versions: " +
                                  s["versions"].dump() + " vs " + first["versions"].dump());
    const int idx = s["shard"]["index"];
    if (!seen.insert(idx).second)
      throw std::invalid_argument("merge: shard " + std::to_string(idx) + " given twice");
    for (const json& r : s["runs"]) runs[r["index"].get<std::size_t>()] = r;
    if (s.contains("logs"))
      for (const json& r : s["logs"]) logs[r["index"].get<std::size_t>()] = r;
    if (s.contains("timing")) {
      wall += s["timing"].value("wall_s", 0.0);
      cpu += s["timing"].value("cpu_s", 0.0);
    }
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int i = 1; i <= count; ++i)
      if (!seen.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    throw std::invalid_argument("merge: shards missing: " + missing + " of " +
                                std::to_string(count));
  }
  const std::size_t total = first["runs_total"];
  if (runs.size() != total)
    throw std::invalid_argument("merge: " + std::to_string(runs.size()) + " runs, the suite has " +
                                std::to_string(total));
  const std::size_t logs_total = first.value("logs_total", std::size_t{0});
  if (logs.size() != logs_total)
    throw std::invalid_argument("merge: " + std::to_string(logs.size()) +
                                " real logs, the suite has " + std::to_string(logs_total));
  json m = first;
  m["shard"] = nullptr;
  m["runs"] = json::array();
  for (auto& [k, r] : runs) m["runs"].push_back(r);
  if (logs_total > 0) {
    m["logs"] = json::array();
    for (auto& [k, r] : logs) m["logs"].push_back(r);
  }
  m["timing"] = {{"wall_s", wall}, {"cpu_s", cpu}, {"merged_shards", count}};
  Aggregate(&m);
  return m;
}

std::string Compare(const json& a, const json& b, bool significant_only,
                    const std::vector<std::pair<std::string, std::string>>& pairs) {
  CompareOptions o;
  o.significant_only = significant_only;
  o.pairs = pairs;
  return Compare(a, b, o);
}

std::string Compare(const json& a, const json& b, const CompareOptions& opt) {
  // Per scenario, grade/model and label: each seed's metrics.
  using Index =
      std::map<std::string,
               std::map<std::string, std::map<std::string, std::map<std::uint64_t, const json*>>>>;
  auto index = [](const json& r) {
    Index m;
    for (const json& run : r["runs"]) {
      const std::string gm =
          run["grade"].get<std::string>() + "/" + run["model"].get<std::string>();
      for (const json& e : run["estimators"])
        m[run["scenario"].get<std::string>()][gm][e["label"].get<std::string>()]
         [run["seed"].get<std::uint64_t>()] = &e["metrics"];
    }
    return m;
  };
  const Index A = index(a), B = index(b);
  std::vector<std::pair<std::string, std::string>> scenarios = opt.scenarios;
  if (scenarios.empty())
    for (const auto& [sc, rest] : A) scenarios.emplace_back(sc, sc);
  std::ostringstream o;
  if (opt.ratio)
    o << "paired comparison, B / A per seed: mean [95% interval] (standard error); '*' where the "
         "interval excludes 1\n";
  else
    o << "paired comparison, B - A per seed: mean [95% interval] (relative to A's mean); '*' where "
         "the interval excludes 0\n";
  std::size_t significant = 0, compared = 0;
  for (const auto& [sa, sb] : scenarios) {
    if (!A.count(sa) || !B.count(sb)) continue;
    for (const auto& [gm, labels] : A.at(sa)) {
      if (!B.at(sb).count(gm)) continue;
      const auto& Bg = B.at(sb).at(gm);
      const std::string g = sa == sb ? sa + "/" + gm : "A " + sa + " vs B " + sb + " (" + gm + ")";
      // Each label with itself, or the pairs given (a label of A may have several partners).
      std::vector<std::pair<std::string, std::string>> todo;
      if (opt.pairs.empty()) {
        for (const auto& [l, seeds] : labels) todo.emplace_back(l, l);
      } else {
        todo = opt.pairs;
      }
      for (const auto& [l, lb] : todo) {
        if (!labels.count(l) || !Bg.count(lb)) continue;
        const auto& seeds = labels.at(l);
        const auto& bs = Bg.at(lb);
        std::vector<std::string> names;
        for (const auto& [seed, m] : seeds)
          for (const auto& [k, v] : m->items())
            if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
        bool header = false;
        for (const std::string& k : names) {
          std::vector<double> d, av;
          for (const auto& [seed, m] : seeds) {
            if (!bs.count(seed)) continue;
            const double x = m->contains(k) ? Get((*m)[k]) : NAN;
            const double y = bs.at(seed)->contains(k) ? Get((*bs.at(seed))[k]) : NAN;
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            if (opt.ratio && x == 0.0) continue;
            d.push_back(opt.ratio ? y / x : y - x);
            av.push_back(x);
          }
          if (d.empty()) continue;
          ++compared;
          const Stat s = ComputeStat(d), sa_stat = ComputeStat(av);
          const double null = opt.ratio ? 1.0 : 0.0;
          const bool sig = s.n >= 2 && std::isfinite(s.lo) && (s.lo > null || s.hi < null);
          significant += sig;
          if (opt.significant_only && !sig) continue;
          if (!header) {
            o << "\n"
              << g << " " << (l == lb ? l : "A " + l + " vs B " + lb) << " (" << s.n
              << " paired seeds)\n";
            header = true;
          }
          char buf[256];
          if (opt.ratio)
            std::snprintf(buf, sizeof buf,
                          "  %-22s A %11.5g  B/A %9.4f [%.4f, %.4f] (se %.4f)  %s\n", k.c_str(),
                          sa_stat.mean, s.mean, s.lo, s.hi, s.se, sig ? "*" : "");
          else
            std::snprintf(buf, sizeof buf,
                          "  %-22s A %11.5g  B-A %+11.4g [%+.4g, %+.4g]  %+7.2f%%  %s\n", k.c_str(),
                          sa_stat.mean, s.mean, s.lo, s.hi,
                          sa_stat.mean != 0.0 ? 100.0 * s.mean / std::abs(sa_stat.mean) : NAN,
                          sig ? "*" : "");
          o << buf;
        }
      }
    }
  }
  o << "\n"
    << compared << " metrics compared, " << significant << " with an interval that excludes "
    << (opt.ratio ? "1" : "0") << " (at 95% about 1 in 20 does so by chance).\n";
  return o.str();
}

json ReadResults(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  json j;
  try {
    in >> j;
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", std::string()) != "seanav-bench results 1")
    throw std::runtime_error(path +
                             ": not a seanav-bench results.json (format 'seanav-bench "
                             "results 1' expected)");
  for (const char* k : {"suite", "versions", "runs", "runs_total", "shard"})
    if (!j.contains(k)) throw std::runtime_error(path + ": missing '" + std::string(k) + "'");
  return j;
}

void WriteJsonFile(const json& j, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(1) << "\n";
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  fs::rename(tmp, path);
}

}  // namespace seanav::bench
