#include "seanav/bench/suite.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "seanav/internal/yaml_reader.h"
#include "seanav/logs/import.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace seanav::bench {

namespace fs = std::filesystem;
using Reader = internal::YamlReader<SuiteError>;

namespace {

std::vector<std::string> Strings(const Reader& r, const YAML::Node& n, const std::string& what) {
  std::vector<std::string> v;
  if (n.IsScalar()) {
    v.push_back(n.Scalar());
    return v;
  }
  if (!n.IsSequence() || n.size() == 0) r.Fail(n, what + ": expected a name or a list of names");
  for (const auto& x : n) {
    if (!x.IsScalar()) r.Fail(x, what + ": expected a name");
    v.push_back(x.Scalar());
  }
  return v;
}

OptionValues Options(const Reader& r, const YAML::Node& n, const std::string& what) {
  OptionValues v;
  if (n.IsNull()) return v;
  if (!n.IsMap()) r.Fail(n, what + ": expected a mapping of option names to values");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) r.Fail(kv.first, what + ": expected an option name");
    if (!kv.second.IsScalar())
      r.Fail(kv.second, what + "." + kv.first.Scalar() + ": expected a single value");
    v.emplace_back(kv.first.Scalar(), kv.second.Scalar());
  }
  return v;
}

// `estimators:` entries: NAME, or {LABEL: {estimator: NAME, options: {...}}}.
std::vector<EstimatorEntry> Estimators(const Reader& r, const YAML::Node& n,
                                       const std::string& what) {
  if (!n.IsSequence() || n.size() == 0)
    r.Fail(n, what + ": expected a list of estimators (NAME or LABEL: {estimator: NAME, ...})");
  std::vector<EstimatorEntry> v;
  for (const auto& x : n) {
    EstimatorEntry e;
    if (x.IsScalar()) {
      e.label = e.name = x.Scalar();
    } else if (x.IsMap() && x.size() == 1) {
      const auto kv = *x.begin();
      if (!kv.first.IsScalar()) r.Fail(kv.first, what + ": expected a label");
      e.label = kv.first.Scalar();
      const std::string w = what + "." + e.label;
      r.Keys(kv.second, w, {"estimator", "options"});
      e.name = r.String(kv.second, "estimator", w);
      if (kv.second["options"]) e.options = Options(r, kv.second["options"], w + ".options");
    } else {
      r.Fail(x, what + ": expected NAME or LABEL: {estimator: NAME, options: {...}}");
    }
    if (e.label.empty() || e.label.find_first_of("/ \t,") != std::string::npos)
      r.Fail(x, what + ": label '" + e.label + "' must be non-empty without '/', ',' or spaces");
    bool known = false;
    for (const EstimatorInfo& info : seanav::Estimators()) known = known || info.name == e.name;
    if (!known) {
      std::string names;
      for (const EstimatorInfo& info : seanav::Estimators())
        names += (names.empty() ? "" : ", ") + info.name;
      r.Fail(x, what + ": unknown estimator '" + e.name + "' (known: " + names + ")");
    }
    if (e.name == "crlb")
      r.Fail(x, what + ": crlb is a bound, not an estimator: set `bound: true` instead");
    v.push_back(std::move(e));
  }
  return v;
}

}  // namespace

bool HasOption(const std::string& estimator, const std::string& option) {
  for (const EstimatorInfo& info : seanav::Estimators())
    if (info.name == estimator)
      for (const OptionInfo& o : info.options())
        if (o.name == option) return true;
  return false;
}

OptionValues OptionsFor(const Suite& suite, const EstimatorEntry& e) {
  OptionValues v;
  for (const auto& kv : suite.options)
    if (HasOption(e.name, kv.first)) v.push_back(kv);
  v.insert(v.end(), e.options.begin(), e.options.end());
  return v;
}

Suite LoadSuite(const std::string& path, const std::vector<std::string>& scenario_dirs,
                const std::vector<std::string>& log_dirs) {
  Suite s;
  s.file = path;
  {
    std::ifstream in(path);
    if (!in) throw SuiteError(path + ": cannot open the suite file");
    std::ostringstream ss;
    ss << in.rdbuf();
    s.text = ss.str();
  }
  YAML::Node root;
  try {
    root = YAML::Load(s.text);
  } catch (const YAML::ParserException& e) {
    throw SuiteError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  const Reader r(path);
  const std::set<std::string> block_keys = {"scenarios",  "grades", "models", "estimators",
                                            "first_seed", "seeds",  "bound"};
  std::set<std::string> top = block_keys;
  top.insert({"name", "description", "options", "truth_rate_hz", "blocks", "logs"});
  r.Keys(root, "suite", top);
  s.name = r.String(root, "name", "suite");
  s.description = r.String(root, "description", "suite", false);
  if (root["options"]) s.options = Options(r, root["options"], "options");
  s.truth_rate_hz = r.Number(root, "truth_rate_hz", "suite", 10.0);
  if (!(s.truth_rate_hz >= 0.0)) r.Fail(root["truth_rate_hz"], "truth_rate_hz: expected >= 0");

  auto read_block = [&](const YAML::Node& n, const Block* defaults, const std::string& where) {
    Block b;
    if (defaults) b = *defaults;
    if (n["scenarios"]) b.scenarios = Strings(r, n["scenarios"], where + ".scenarios");
    if (n["grades"]) b.grades = Strings(r, n["grades"], where + ".grades");
    if (n["models"]) b.models = Strings(r, n["models"], where + ".models");
    if (n["estimators"]) b.estimators = Estimators(r, n["estimators"], where + ".estimators");
    if (n["first_seed"]) {
      const double x = r.Number(n, "first_seed", where);
      // Checked before the cast: a double beyond uint64 is undefined behaviour to cast.
      if (!(x >= 0.0 && x < 18446744073709551616.0) || x != std::floor(x))
        r.Fail(n["first_seed"], where + ".first_seed: expected an integer >= 0");
      b.first_seed = static_cast<std::uint64_t>(x);
    }
    if (n["seeds"]) {
      const double x = r.Number(n, "seeds", where);
      if (x < 1 || x > 1e6 || x != static_cast<double>(static_cast<int>(x)))
        r.Fail(n["seeds"], where + ".seeds: expected an integer >= 1");
      b.seeds = static_cast<int>(x);
    }
    b.bound = r.Bool(n, "bound", where, b.bound);
    return b;
  };
  Block defaults;
  defaults.grades = {"industrial"};
  defaults.models = {"matched"};
  defaults = read_block(root, &defaults, "suite");
  // A suite of real logs alone has no simulated block.
  const bool sim_runs = root["blocks"] || root["scenarios"] || !root["logs"];
  if (!sim_runs) {
  } else if (root["blocks"]) {
    const YAML::Node bl = root["blocks"];
    if (!bl.IsSequence() || bl.size() == 0) r.Fail(bl, "blocks: expected a list of mappings");
    for (std::size_t i = 0; i < bl.size(); ++i) {
      const std::string where = "blocks[" + std::to_string(i) + "]";
      r.Keys(bl[i], where, block_keys);
      s.blocks.push_back(read_block(bl[i], &defaults, where));
    }
  } else {
    s.blocks.push_back(defaults);
  }
  // Everything checked before any run: scenarios, grades, models, estimators and options.
  std::set<std::string> labels_seen;
  for (std::size_t i = 0; i < s.blocks.size(); ++i) {
    const Block& b = s.blocks[i];
    const std::string where = root["blocks"] ? "blocks[" + std::to_string(i) + "]" : "suite";
    const YAML::Node at = root["blocks"] ? root["blocks"][i] : root;
    if (b.scenarios.empty()) r.Fail(at, where + ": no scenarios");
    if (b.estimators.empty()) r.Fail(at, where + ": no estimators");
    for (const std::string& sc : b.scenarios) {
      try {
        (void)sim::FindScenario(sc, scenario_dirs);
      } catch (const std::exception& e) {
        r.Fail(at["scenarios"] ? at["scenarios"] : root["scenarios"], where + ": " + e.what());
      }
    }
    for (const std::string& g : b.grades)
      for (const std::string& m : b.models) {
        sim::SimulationOptions so;
        so.imu_grade = g;
        so.model = m;
        so.truth_rate_hz = s.truth_rate_hz;
        if (const std::string err = so.Validate(); !err.empty()) r.Fail(at, where + ": " + err);
      }
    std::set<std::string> labels;
    for (const EstimatorEntry& e : b.estimators) {
      if (!labels.insert(e.label).second)
        r.Fail(at["estimators"], where + ": estimator label '" + e.label + "' twice");
      try {
        (void)MakeEstimator(e.name, OptionsFor(s, e));
      } catch (const std::exception& ex) {
        r.Fail(at["estimators"] ? at["estimators"] : root["estimators"],
               where + ": estimator '" + e.label + "': " + ex.what());
      }
      labels_seen.insert(e.name);
    }
  }
  if (root["logs"]) {
    const YAML::Node lg = root["logs"];
    if (!lg.IsSequence() || lg.size() == 0) r.Fail(lg, "logs: expected a list of mappings");
    const fs::path here = fs::path(path).parent_path();
    std::set<std::string> names;
    for (std::size_t i = 0; i < lg.size(); ++i) {
      const YAML::Node n = lg[i];
      const std::string where = "logs[" + std::to_string(i) + "]";
      r.Keys(
          n, where,
          {"name", "config", "log_dir", "outages", "score_quality", "yaw_reference", "estimators"});
      LogEntry e;
      const std::string config = r.String(n, "config", where);
      std::string file = logs::FindImportConfig(config, log_dirs);
      if (file.empty() && fs::is_regular_file(here / config)) file = (here / config).string();
      if (file.empty()) {
        std::string list;
        for (const std::string& c : logs::ListImportConfigs(log_dirs))
          list += (list.empty() ? "" : ", ") + c;
        r.Fail(n["config"], where + ".config: no import config '" + config +
                                "' (data/logs/NAME/import.yaml: " +
                                (list.empty() ? "none found" : list) + "; or a path)");
      }
      e.config = file;
      logs::ImportConfig ic;
      try {
        ic = logs::ReadImportConfig(file);
      } catch (const std::exception& ex) {
        r.Fail(n["config"], where + ".config: " + ex.what());
      }
      e.name = r.String(n, "name", where, false);
      if (e.name.empty()) e.name = ic.name.empty() ? config : ic.name;
      if (e.name.find_first_of("/ \t,") != std::string::npos)
        r.Fail(n, where + ": name '" + e.name + "' must be without '/', ',' or spaces");
      if (!names.insert(e.name).second) r.Fail(n, where + ": log '" + e.name + "' twice");
      const std::string dir = r.String(n, "log_dir", where, false);
      if (!dir.empty()) e.log_dir = fs::path(dir).is_absolute() ? dir : (here / dir).string();
      if (n["outages"]) {
        const YAML::Node o = n["outages"];
        const std::string w = where + ".outages";
        r.Keys(o, w, {"start_s", "length_s", "spacing_s", "end_margin_s"});
        e.outages.start_s = r.Number(o, "start_s", w, e.outages.start_s);
        e.outages.length_s = r.Number(o, "length_s", w, e.outages.length_s);
        e.outages.spacing_s = r.Number(o, "spacing_s", w, e.outages.spacing_s);
        e.outages.end_margin_s = r.Number(o, "end_margin_s", w, e.outages.end_margin_s);
        if (const std::string err = e.outages.Validate(); !err.empty()) r.Fail(o, w + ": " + err);
      } else {
        r.Fail(n, where + ": missing 'outages' {start_s, length_s, spacing_s, end_margin_s}");
      }
      if (n["score_quality"]) {
        const YAML::Node q = n["score_quality"];
        e.score_quality.clear();
        if (!q.IsSequence())
          r.Fail(q, where + ".score_quality: expected a list of flags ([] = all)");
        for (const auto& x : q) {
          const double v = r.ToNumber(x, where + ".score_quality");
          if (v != std::floor(v) || v < 0 || v > 9)
            r.Fail(x, where + ".score_quality: expected integer flags 0-9");
          e.score_quality.push_back(static_cast<int>(v));
        }
      }
      e.estimators = n["estimators"] ? Estimators(r, n["estimators"], where + ".estimators")
                                     : defaults.estimators;
      if (e.estimators.empty()) r.Fail(n, where + ": no estimators (here or at the top level)");
      std::set<std::string> labels;
      for (const EstimatorEntry& x : e.estimators) {
        if (!labels.insert(x.label).second)
          r.Fail(n, where + ": estimator label '" + x.label + "' twice");
        try {
          (void)MakeEstimator(x.name, OptionsFor(s, x));
        } catch (const std::exception& ex) {
          r.Fail(n["estimators"] ? n["estimators"] : root["estimators"],
                 where + ": estimator '" + x.label + "': " + ex.what());
        }
        labels_seen.insert(x.name);
      }
      if (n["yaw_reference"]) {
        const YAML::Node y = n["yaw_reference"];
        const std::string w = where + ".yaw_reference";
        if (y.IsNull()) {
          e.yaw_reference.clear();
        } else {
          r.Keys(y, w, {"label", "from_s", "within_deg"});
          e.yaw_reference = r.String(y, "label", w);
          e.yaw_from_s = r.Number(y, "from_s", w, e.yaw_from_s);
          e.yaw_within_deg = r.Number(y, "within_deg", w, e.yaw_within_deg);
          if (!(e.yaw_within_deg > 0.0)) r.Fail(y, w + ".within_deg: expected > 0");
        }
      }
      if (!e.yaw_reference.empty() && !labels.count(e.yaw_reference)) {
        if (n["yaw_reference"])
          r.Fail(n["yaw_reference"],
                 where + ".yaw_reference: no estimator labelled '" + e.yaw_reference + "'");
        e.yaw_reference.clear();  // the default reference, batch, is not run: no comparison
      }
      s.logs.push_back(std::move(e));
    }
  }
  for (const auto& kv : s.options) {
    bool used = false;
    for (const std::string& name : labels_seen) used = used || HasOption(name, kv.first);
    if (!used) r.Fail(root["options"], "options: no estimator of the suite has '" + kv.first + "'");
  }
  return s;
}

std::string FindSuite(const std::string& name_or_path, const std::vector<std::string>& dirs) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  std::set<std::string> found;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / (name_or_path + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
    if (fs::is_directory(d))
      for (const auto& f : fs::directory_iterator(d))
        if (f.path().extension() == ".yaml") found.insert(f.path().stem().string());
  }
  std::string list;
  for (const std::string& f : found) list += (list.empty() ? "" : ", ") + f;
  throw SuiteError("suite '" + name_or_path +
                   "' not found (suites: " + (list.empty() ? "none" : list) + ")");
}

std::string Run::Key() const { return Group() + "/seed" + std::to_string(seed); }
std::string Run::Group() const { return scenario + "/" + grade + "/" + model; }

std::vector<Run> ExpandRuns(const Suite& suite, const std::vector<std::string>& scenario_dirs) {
  std::vector<Run> runs;
  std::set<std::string> keys;
  for (std::size_t b = 0; b < suite.blocks.size(); ++b) {
    const Block& bl = suite.blocks[b];
    for (const std::string& sc : bl.scenarios) {
      const std::string file = sim::FindScenario(sc, scenario_dirs);
      const std::string name = sim::LoadScenario(file).name;
      for (const std::string& g : bl.grades)
        for (const std::string& m : bl.models)
          for (int k = 0; k < bl.seeds; ++k) {
            Run r;
            r.index = runs.size();
            r.block = b;
            r.scenario = name;
            r.scenario_file = file;
            r.grade = g;
            r.model = m;
            r.seed = bl.first_seed + static_cast<std::uint64_t>(k);
            if (!keys.insert(r.Key()).second)
              throw SuiteError(suite.file + ": run " + r.Key() + " comes from two blocks");
            runs.push_back(r);
          }
    }
  }
  return runs;
}

std::vector<Run> ShardRuns(const std::vector<Run>& runs, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw std::invalid_argument("shard " + std::to_string(index) + "/" + std::to_string(count) +
                                ": expected 1 <= I <= N");
  std::vector<Run> v;
  for (const Run& r : runs)
    if (r.index % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1))
      v.push_back(r);
  return v;
}

}  // namespace seanav::bench
