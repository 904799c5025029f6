#include "seanav/bench/suite.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "seanav/internal/yaml_reader.h"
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

Suite LoadSuite(const std::string& path, const std::vector<std::string>& scenario_dirs) {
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
  top.insert({"name", "description", "options", "truth_rate_hz", "blocks"});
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
  if (root["blocks"]) {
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
