// seanav-bench: every estimator on the same simulated voyages, beside the Cramer-Rao bound; a
// suite's runs, results.json, per-run CSVs, report.md, figures, shards and their merge, paired
// comparisons and the accuracy baselines (docs/benchmarks.md).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "app_common.h"
#include "seanav/bench/baselines.h"
#include "seanav/bench/real_logs.h"
#include "seanav/bench/results.h"
#include "seanav/bench/runner.h"
#include "seanav/bench/suite.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/estimator.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace seanav;
using namespace seanav::bench;
using nlohmann::json;

namespace {

constexpr const char* kProgram = "seanav-bench";

std::string DefaultCache() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return (fs::path(x) / "seanav" / "datasets").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".cache" / "seanav" / "datasets").string();
  return "";
}

std::string Duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600,
                  (static_cast<int>(s) % 3600) / 60);
  return buf;
}

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The report and the figures of an output folder holding results.json and runs/.
int WriteReport(const json& results, const std::string& out, bool plots, bool quiet) {
  int status = 0;
  if (plots) {
    if (!app::RunPlotScript(kProgram, "plot_bench.py", out, "The tables and report.md stand."))
      status = 1;
  }
  std::vector<std::string> figures;
  if (fs::is_directory(fs::path(out) / "figures"))
    for (const auto& f : fs::directory_iterator(fs::path(out) / "figures"))
      if (f.path().extension() == ".png") figures.push_back(f.path().filename().string());
  std::sort(figures.begin(), figures.end());
  const std::string md = (fs::path(out) / "report.md").string();
  std::ofstream(md + ".tmp", std::ios::trunc) << FormatReport(results, figures);
  fs::rename(md + ".tmp", md);
  if (!quiet)
    std::fprintf(stderr, "%s: wrote %s/ (results.json, report.md, runs/, figures/)\n", kProgram,
                 out.c_str());
  return status;
}

json EstimatorRecords(const Suite& suite) {
  json e = json::object();
  for (const Block& b : suite.blocks)
    for (const EstimatorEntry& x : b.estimators) {
      json o = json::object();
      for (const auto& [k, v] : MakeEstimator(x.name, OptionsFor(suite, x))->options()) o[k] = v;
      e[x.label] = {{"estimator", x.name}, {"options", o}};
    }
  return e;
}

int Merge(int argc, char** argv) {
  std::string out;
  std::vector<std::string> inputs;
  po::options_description opts(
      "seanav-bench merge: join the shards of one suite into one results.json and report\n\n"
      "Usage: seanav-bench merge --out DIR SHARD_DIR... (each holding results.json and runs/)\n\n"
      "Options");
  opts.add_options()("help,h", "print this help")("out,o", po::value(&out), "output folder")(
      "inputs", po::value(&inputs)->composing(), "shard folders")("no-plots", "no figures")(
      "quiet,q", "nothing on stderr but errors");
  po::positional_options_description pos;
  pos.add("inputs", -1);
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-bench merge", argc, argv, opts, &vm, &pos);
      rc >= 0)
    return rc;
  if (out.empty() || inputs.empty()) {
    std::cerr << "seanav-bench merge: --out and at least one shard folder are required\n";
    return 2;
  }
  try {
    std::vector<json> shards;
    for (const std::string& in : inputs)
      shards.push_back(ReadResults((fs::path(in) / "results.json").string()));
    const json merged = bench::Merge(shards);
    fs::create_directories(out);
    for (const std::string& in : inputs)
      if (fs::is_directory(fs::path(in) / "runs") &&
          fs::weakly_canonical(in) != fs::weakly_canonical(out))
        fs::copy(fs::path(in) / "runs", fs::path(out) / "runs",
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    WriteJsonFile(merged, (fs::path(out) / "results.json").string());
    std::cout << FormatTables(merged);
    return WriteReport(merged, out, !vm.count("no-plots"), vm.count("quiet") > 0);
  } catch (const std::exception& e) {
    std::cerr << "seanav-bench merge: " << e.what() << "\n";
    return 1;
  }
}

int Compare(int argc, char** argv) {
  std::vector<std::string> inputs, pair_args, scenario_args;
  po::options_description opts(
      "seanav-bench compare: paired comparison of two results (same suite, same seeds)\n\n"
      "Usage: seanav-bench compare A B [--pair LA=LB ...] [--scenario SA=SB ...] [--ratio]\n"
      "                            [--significant]\n"
      "       (A, B: results.json files or the folders holding them; the same one for an\n"
      "       ablation against its base, e.g. --pair batch=batch-huber, or for two scenarios\n"
      "       of one seed_name, e.g. --scenario coastal=coastal_outliers_30_100 --ratio)\n\n"
      "For every group, estimator and metric both have: the per-seed difference B - A, its mean,\n"
      "95% interval (Student's t over the paired seeds) and relative change; '*' marks an\n"
      "interval that excludes 0. With --ratio: the per-seed ratio B / A, its mean, 95% interval\n"
      "and standard error; '*' marks an interval that excludes 1.\n\nOptions");
  opts.add_options()("help,h", "print this help")("inputs", po::value(&inputs)->composing(),
                                                  "A and B")(
      "significant", "print only the metrics whose interval excludes 0")(
      "pair", po::value(&pair_args)->composing(),
      "LA=LB: compare label LA of A with label LB of B (repeatable; default: each label with "
      "itself)")("scenario", po::value(&scenario_args)->composing(),
                 "SA=SB: compare scenario SA of A with scenario SB of B, grade and model alike "
                 "(repeatable; default: each scenario with itself)")(
      "ratio", "the per-seed ratio B / A instead of the difference");
  po::positional_options_description pos;
  pos.add("inputs", -1);
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine("seanav-bench compare", argc, argv, opts, &vm, &pos);
      rc >= 0)
    return rc;
  if (inputs.size() != 2) {
    std::cerr << "seanav-bench compare: give two results (A B)\n";
    return 2;
  }
  try {
    json r[2];
    for (int i = 0; i < 2; ++i) {
      std::string p = inputs[static_cast<std::size_t>(i)];
      if (fs::is_directory(p)) p = (fs::path(p) / "results.json").string();
      r[i] = ReadResults(p);
    }
    if (r[0]["suite"]["text"] != r[1]["suite"]["text"])
      std::cerr << "seanav-bench compare: note: the two suites' texts differ; only what both ran "
                   "is compared\n";
    auto split = [](const std::string& p, const char* flag, const char* form) {
      const auto eq = p.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
        throw std::invalid_argument(std::string(flag) + ": expected " + form + ", got '" + p + "'");
      return std::make_pair(p.substr(0, eq), p.substr(eq + 1));
    };
    bench::CompareOptions co;
    co.significant_only = vm.count("significant") > 0;
    co.ratio = vm.count("ratio") > 0;
    for (const std::string& p : pair_args) co.pairs.push_back(split(p, "--pair", "LA=LB"));
    for (const std::string& p : scenario_args)
      co.scenarios.push_back(split(p, "--scenario", "SA=SB"));
    std::cout << "A: " << inputs[0] << "\nB: " << inputs[1] << "\n"
              << bench::Compare(r[0], r[1], co);
  } catch (const std::exception& e) {
    std::cerr << "seanav-bench compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "merge") return Merge(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "compare") return Compare(argc - 1, argv + 1);
  std::string suite_arg, out, shard, cache_dir = DefaultCache(), baselines_dir;
  std::vector<std::string> log_dir_args;
  int jobs = 0, seeds = 0;
#ifdef SEANAV_SOURCE_DATA_DIR
  baselines_dir = std::string(SEANAV_SOURCE_DATA_DIR) + "/baselines";
#endif
  po::options_description opts(
      "seanav-bench: every estimator on the same simulated voyages, beside the Cramer-Rao bound\n"
      "(docs/benchmarks.md)\n\n"
      "Usage: seanav-bench [--suite NAME|FILE] [--out DIR] [--jobs N] [--shard I/N] [-q]\n"
      "       seanav-bench --suite NAME --update-baselines\n"
      "       seanav-bench merge --out DIR SHARD_DIR...\n"
      "       seanav-bench compare A B\n\n"
      "Runs every run of the suite (scenario x IMU grade x sensor model x seed; data/suites/),\n"
      "each estimator on the same data set, crlb beside them on model-matched data, and writes\n"
      "DIR/results.json (every metric of every run, the suite, versions, options, timing),\n"
      "DIR/runs/<scenario>/<grade>/<model>/seed<N>/<label>.csv (errors over time), report.md and\n"
      "figures/*.png; prints the comparison table. A suite's real logs (`logs:`, e.g. --suite\n"
      "drive) are imported, every estimator run with all fixes and with an outage schedule's\n"
      "fixes withheld, and scored on those (DIR/runs/log/<name>/); an absent log is skipped,\n"
      "saying so.\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "suite,s", po::value(&suite_arg)->default_value("default"),
      "suite name (data/suites) or YAML file")(
      "out,o", po::value(&out),
      "output folder (default bench/<suite>, or bench/<suite>-shardIofN)")(
      "jobs,j", po::value(&jobs)->default_value(0),
      "runs in parallel, each single-threaded (0 = the number of cores)")(
      "shard", po::value(&shard), "I/N: run only the I-th of N deterministic slices (1-based)")(
      "seeds", po::value(&seeds)->default_value(0),
      "override every block's number of seeds (0 = the suite's)")(
      "cache", po::value(&cache_dir)->default_value(cache_dir),
      "simulated data sets are kept here by a hash of the scenario file, grade, model, seed "
      "and simulator version")("no-cache", "simulate every data set, store nothing")(
      "no-plots", "no figures")("list", "list the suites")(
      "log-dir", po::value(&log_dir_args)->composing(),
      "[NAME=]DIR: the folder of the suite's real log NAME (of every log without NAME=), "
      "instead of the suite's or its import config's log_dir (repeatable)")(
      "update-baselines",
      "run each block's first seed and rewrite data/baselines/<suite>.yaml (say why in the "
      "commit)")("baselines-dir", po::value(&baselines_dir)->default_value(baselines_dir),
                 "where --update-baselines writes")("quiet,q", "no progress on stderr");
  po::variables_map vm;
  if (const int rc = app::ParseCommandLine(kProgram, argc, argv, opts, &vm); rc >= 0) return rc;
  const bool quiet = vm.count("quiet") > 0;
  if (jobs < 0 || seeds < 0) {
    std::cerr << "seanav-bench: --jobs and --seeds must be >= 0\n";
    return 2;
  }
  try {
    const std::vector<std::string> scenario_dirs = app::DataDirs("scenarios");
    const std::vector<std::string> log_dirs = app::DataDirs("logs");
    if (vm.count("list")) {
      for (const std::string& d : app::DataDirs("suites")) {
        if (!fs::is_directory(d)) continue;
        std::vector<fs::path> files;
        for (const auto& f : fs::directory_iterator(d))
          if (f.path().extension() == ".yaml") files.push_back(f.path());
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files) {
          const Suite s = LoadSuite(f.string(), scenario_dirs, log_dirs);
          const std::size_t n = ExpandRuns(s, scenario_dirs).size();
          std::string what = std::to_string(n) + " runs";
          if (!s.logs.empty())
            what = (n ? what + ", " : std::string()) + std::to_string(s.logs.size()) +
                   (s.logs.size() == 1 ? " real log" : " real logs");
          std::printf("%-14s %-16s %s\n", s.name.c_str(), what.c_str(), s.description.c_str());
        }
        break;
      }
      return 0;
    }
    Suite suite = LoadSuite(FindSuite(suite_arg, app::DataDirs("suites")), scenario_dirs, log_dirs);
    if (seeds > 0)
      for (Block& b : suite.blocks) b.seeds = seeds;
    for (const std::string& a : log_dir_args) {
      const auto eq = a.find('=');
      const std::string name = eq == std::string::npos ? "" : a.substr(0, eq);
      const std::string dir = eq == std::string::npos ? a : a.substr(eq + 1);
      bool used = false;
      for (LogEntry& l : suite.logs)
        if (name.empty() || l.name == name) {
          l.log_dir = fs::absolute(dir).string();
          used = true;
        }
      if (!used)
        throw std::invalid_argument("--log-dir " + a + ": the suite has no real log" +
                                    (name.empty() ? "" : " named '" + name + "'"));
    }
    const std::vector<Run> all = ExpandRuns(suite, scenario_dirs);
    std::vector<Run> runs = all;
    json shard_json = nullptr;
    const bool update = vm.count("update-baselines") > 0;
    // The real logs to run: all, none for the baselines (a log that is not ours cannot be a
    // baseline every clone checks), a share of them in a shard.
    std::vector<std::size_t> log_runs;
    for (std::size_t j = 0; j < suite.logs.size(); ++j) log_runs.push_back(j);
    if (update) {
      if (!shard.empty()) throw std::invalid_argument("--update-baselines runs the whole suite");
      runs = BaselineRuns(all, suite);
      if (!log_runs.empty() && !quiet)
        std::fprintf(stderr, "%s: the suite's %zu real logs are not baselined (not ours)\n",
                     kProgram, log_runs.size());
      log_runs.clear();
    }
    if (!shard.empty()) {
      int i = 0, n = 0;
      char rest = 0;
      if (std::sscanf(shard.c_str(), "%d/%d%c", &i, &n, &rest) != 2)
        throw std::invalid_argument("--shard: expected I/N, e.g. 2/4, got '" + shard + "'");
      runs = ShardRuns(all, i, n);
      std::vector<std::size_t> mine;
      for (std::size_t j : log_runs)
        if (j % static_cast<std::size_t>(n) == static_cast<std::size_t>(i - 1)) mine.push_back(j);
      log_runs = mine;
      shard_json = {{"index", i}, {"count", n}};
      if (out.empty())
        out = "bench/" + suite.name + "-shard" + std::to_string(i) + "of" + std::to_string(n);
    }
    if (out.empty()) out = "bench/" + suite.name + (update ? "-baselines" : "");
    const DatasetCache cache{vm.count("no-cache") ? "" : cache_dir};
    if (!cache.dir.empty()) fs::create_directories(cache.dir);
    fs::create_directories(out);
    if (fs::exists(fs::path(out) / "runs")) fs::remove_all(fs::path(out) / "runs");

    const std::size_t n_tasks = runs.size() + log_runs.size();
    const int n_threads = std::max(
        1, std::min<int>(jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()),
                         static_cast<int>(std::max<std::size_t>(1, n_tasks))));
    if (!quiet)
      std::fprintf(stderr, "%s: suite %s, %zu runs%s%s, %d jobs, data set cache %s\n", kProgram,
                   suite.name.c_str(), runs.size(),
                   log_runs.empty() ? ""
                                    : (" and " + std::to_string(log_runs.size()) + " real log" +
                                       (log_runs.size() == 1 ? "" : "s"))
                                          .c_str(),
                   shard.empty()
                       ? ""
                       : (" (shard " + shard + " of " + std::to_string(all.size()) + ")").c_str(),
                   n_threads, cache.dir.empty() ? "off" : cache.dir.c_str());
    // Progress weighs each run by its voyage's length (s): runs differ by 100x in cost.
    std::map<std::string, double> span_of;
    std::vector<double> weight(n_tasks);
    double total_weight = 0.0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      auto it = span_of.find(runs[k].scenario_file);
      if (it == span_of.end()) {
        const sim::Truth truth = sim::MakeTruth(sim::LoadScenario(runs[k].scenario_file));
        it = span_of.emplace(runs[k].scenario_file, NsToSeconds(truth.t_end() - truth.t0())).first;
      }
      weight[k] = std::max(1.0, it->second);
      total_weight += weight[k];
    }
    // A real log runs every estimator twice; its span is known once imported: weigh it as an
    // hour of voyage.
    for (std::size_t j = 0; j < log_runs.size(); ++j) {
      weight[runs.size() + j] = 3600.0;
      total_weight += 3600.0;
    }
    double done_weight = 0.0;
    std::vector<json> records(runs.size()), log_records(log_runs.size());
    std::atomic<std::size_t> next{0};
    std::size_t done = 0, running = 0;
    std::mutex mu;
    std::string first_error;
    const auto start = std::chrono::steady_clock::now();
    const double cpu0 = ProcessCpuSeconds();
    // On a terminal one line redrawn; into a file or pipe a line per finished run.
    const bool tty = isatty(fileno(stderr)) != 0;
    auto progress = [&](bool finished) {  // under mu
      if (quiet || (!tty && !finished)) return;
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::string eta = "?";
      if (done_weight > 0.0) eta = Duration(el / done_weight * (total_weight - done_weight));
      std::fprintf(stderr, "%s%s: %zu of %zu runs done, %zu running, %s elapsed, ETA %s%s",
                   tty ? "\r" : "", kProgram, done, n_tasks, running, Duration(el).c_str(),
                   eta.c_str(), tty ? "   " : "\n");
    };
    // The longest voyages start first, so the last runs do not leave cores idle; the results
    // keep the suite's order whatever the order of execution.
    std::vector<std::size_t> order(n_tasks);
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
    auto worker = [&] {
      for (;;) {
        const std::size_t next_k = next++;
        if (next_k >= n_tasks) return;
        const std::size_t k = order[next_k];
        {
          std::lock_guard<std::mutex> lock(mu);
          if (!first_error.empty()) return;
          ++running;
          progress(false);
        }
        const bool is_log = k >= runs.size();
        const std::string key =
            is_log ? "log/" + suite.logs[log_runs[k - runs.size()]].name : runs[k].Key();
        try {
          if (is_log)
            log_records[k - runs.size()] = RunLog(suite, log_runs[k - runs.size()], out);
          else
            records[k] = RunOne(suite, runs[k], cache, out);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mu);
          if (first_error.empty()) first_error = key + ": " + e.what();
        }
        std::lock_guard<std::mutex> lock(mu);
        --running;
        ++done;
        done_weight += weight[k];
        progress(true);
      }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < n_threads; ++i) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    if (!quiet && tty) std::fprintf(stderr, "\n");
    if (!first_error.empty()) throw std::runtime_error(first_error);
    // What the estimators logged: the first lines here, all of them in results.json.
    std::size_t n_log = 0;
    constexpr std::size_t kLogLines = 8;
    for (const json& r : records)
      for (const json& e : r["estimators"])
        for (const auto& l : e["log"])
          if (!quiet && n_log++ < kLogLines)
            std::fprintf(stderr, "%s %s: %s\n", r["key"].get<std::string>().c_str(),
                         e["label"].get<std::string>().c_str(), l.get<std::string>().c_str());
    for (const json& r : log_records) {
      if (!r["skipped"].is_null()) {
        std::fprintf(stderr, "%s: real log %s skipped: %s\n", kProgram,
                     r["name"].get<std::string>().c_str(), r["skipped"].get<std::string>().c_str());
        continue;
      }
      for (const json& e : r["estimators"])
        for (const char* part : {"full", "outages"}) {
          const json& lines = std::string(part) == "full" ? e["full"]["log"] : e["outage_log"];
          for (const auto& l : lines)
            if (!quiet && n_log++ < kLogLines)
              std::fprintf(stderr, "%s %s (%s): %s\n", r["key"].get<std::string>().c_str(),
                           e["label"].get<std::string>().c_str(),
                           std::string(part) == "full" ? "every fix" : "withheld fixes",
                           l.get<std::string>().c_str());
        }
    }
    if (!quiet && n_log > kLogLines)
      std::fprintf(stderr, "... and %zu more estimator log lines (runs[].estimators[].log in %s)\n",
                   n_log - kLogLines, (fs::path(out) / "results.json").c_str());

    json results;
    results["format"] = "seanav-bench results 1";
    results["suite"] = {{"name", suite.name},
                        {"description", suite.description},
                        {"file", suite.file},
                        {"text", suite.text},
                        {"seeds_override", seeds}};
    results["versions"] = {{"seanav", app::ProgramVersion()}, {"simulator", SimulatorVersion()}};
    results["estimators"] = EstimatorRecords(suite);
    results["runs_total"] = update ? runs.size() : all.size();
    results["shard"] = shard_json;
    results["runs"] = records;
    if (!suite.logs.empty()) {
      results["logs"] = log_records;
      results["logs_total"] = update ? 0 : suite.logs.size();
    }
    results["timing"] = {
        {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
        {"cpu_s", ProcessCpuSeconds() - cpu0},
        {"jobs", n_threads}};
    Aggregate(&results);
    WriteJsonFile(results, (fs::path(out) / "results.json").string());
    std::cout << "suite " << suite.name << ": " << runs.size() << " runs"
              << (log_runs.empty() ? "" : " and " + std::to_string(log_runs.size()) + " real logs")
              << " in " << Duration(results["timing"]["wall_s"].get<double>()) << " (" << n_threads
              << " jobs)\n\n"
              << FormatTables(results);
    if (update) {
      if (baselines_dir.empty()) throw std::invalid_argument("--baselines-dir is required");
      Baselines b;
      for (const json& r : records) {
        const BaselineCases c = BaselineMetrics(r);
        b.cases.insert(c.begin(), c.end());
      }
      const std::string path = (fs::path(baselines_dir) / (suite.name + ".yaml")).string();
      WriteBaselines(path, suite, b);
      std::printf("\nwrote %s (%zu cases); say why in the commit\n", path.c_str(), b.cases.size());
    }
    if (!quiet && !cache.dir.empty()) {
      // The cache is never pruned: say what it holds (an hour of voyage is about 60 MB).
      std::uintmax_t bytes = 0;
      std::size_t entries = 0;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(cache.dir, ec)) {
        if (!e.is_directory()) continue;
        ++entries;
        for (const auto& f : fs::recursive_directory_iterator(e.path(), ec))
          if (f.is_regular_file()) bytes += f.file_size();
      }
      std::fprintf(stderr,
                   "%s: data set cache %s holds %zu data sets, %.0f MB (--no-cache to keep none; "
                   "remove the folder to reclaim it)\n",
                   kProgram, cache.dir.c_str(), entries, static_cast<double>(bytes) / 1e6);
    }
    return WriteReport(results, out, !vm.count("no-plots") && shard.empty(), quiet);
  } catch (const std::exception& e) {
    std::cerr << "\nseanav-bench: " << e.what() << "\n";
    return 1;
  }
}
