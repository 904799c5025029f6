#include "seanav/bench/baselines.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "seanav/core/csv.h"

namespace seanav::bench {

using nlohmann::json;

BaselineCases BaselineMetrics(const json& run) {
  BaselineCases c;
  const std::string key = run["key"];
  for (const json& e : run["estimators"]) {
    auto& m = c[key + "/" + e["label"].get<std::string>()];
    for (const char* k : {"pos3d_rms_m", "h_rms_m", "h_p95_m", "vel_rms_m_s", "att_rms_deg",
                          "yaw_rms_deg", "nees_pos"})
      if (e["metrics"].contains(k) && e["metrics"][k].is_number())
        m[k] = e["metrics"][k].get<double>();
  }
  if (run["bound"].is_object()) {
    auto& m = c[key + "/crlb"];
    for (const auto& [k, v] : run["bound"].items())
      if (k != "epochs" && v.is_number()) m[k] = v.get<double>();
  }
  return c;
}

std::vector<Run> BaselineRuns(const std::vector<Run>& runs, const Suite& suite) {
  std::vector<Run> v;
  for (const Run& r : runs)
    if (r.seed == suite.blocks.at(r.block).first_seed) v.push_back(r);
  return v;
}

Baselines ReadBaselines(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open (make it with seanav-bench --update-baselines)");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  // A scalar as a number or a name, else an error naming the line (not yaml-cpp's exception).
  auto fail = [&](const YAML::Node& n, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  };
  auto number = [&](const YAML::Node& n) {
    try {
      if (n.IsScalar()) return n.as<double>();
    } catch (const YAML::Exception&) {
    }
    fail(n, "expected a number");
    return 0.0;
  };
  auto name = [&](const YAML::Node& n) {
    if (!n.IsScalar()) fail(n, "expected a name, got a list or a mapping");
    return n.Scalar();
  };
  Baselines b;
  if (!root.IsMap() || !root["relative_tolerance"] || !root["cases"] || !root["cases"].IsMap())
    throw std::runtime_error(path + ": expected relative_tolerance and a mapping cases");
  b.relative_tolerance = number(root["relative_tolerance"]);
  for (const auto& c : root["cases"]) {
    if (!c.second.IsMap()) fail(c.second, "expected a mapping of metrics");
    for (const auto& m : c.second) b.cases[name(c.first)][name(m.first)] = number(m.second);
  }
  return b;
}

void WriteBaselines(const std::string& path, const Suite& suite, const Baselines& b) {
  YAML::Node root;
  root["relative_tolerance"] = FormatDouble(b.relative_tolerance);
  for (const auto& [key, metrics] : b.cases)
    for (const auto& [name, value] : metrics) root["cases"][key][name] = FormatDouble(value);
  YAML::Emitter em;
  em << YAML::Comment("Accuracy baselines of suite '" + suite.name +
                      "' (each block's first seed), written by seanav-bench --suite " + suite.name +
                      " --update-baselines; checked by tests/bench/baselines_test.cc, where the "
                      "absolute bounds live.")
     << root;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << em.c_str() << "\n";
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot write");
}

std::vector<std::string> CheckBaselines(const Baselines& baseline, const BaselineCases& measured) {
  std::vector<std::string> bad;
  auto text = [](double x) {
    std::ostringstream o;
    o.precision(6);
    o << x;
    return o.str();
  };
  for (const auto& [key, metrics] : measured) {
    const auto it = baseline.cases.find(key);
    if (it == baseline.cases.end()) {
      bad.push_back(key + ": no baseline (seanav-bench --update-baselines, and say why)");
      continue;
    }
    for (const auto& [name, value] : metrics) {
      const auto b = it->second.find(name);
      if (b == it->second.end()) {
        bad.push_back(key + "." + name + ": no baseline");
        continue;
      }
      const double tol = baseline.relative_tolerance * std::abs(b->second) + 1e-9;
      if (!(std::abs(value - b->second) <= tol))
        bad.push_back(key + "." + name + ": " + text(value) + ", baseline " + text(b->second) +
                      " (tolerance " + text(tol) + ")");
    }
    for (const auto& [name, value] : it->second)
      if (!metrics.count(name))
        bad.push_back(key + "." + name + ": measured none, baseline " + text(value));
  }
  for (const auto& [key, metrics] : baseline.cases)
    if (!measured.count(key)) bad.push_back(key + ": in the baseline but not measured");
  return bad;
}

}  // namespace seanav::bench
