// Small helpers shared by the seanav-* programs: where data/ and the plot scripts are, the
// common command-line handling (--help, --version, usage errors), and running a plot script.
#pragma once

#include <ceres/version.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <boost/program_options.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/core/atomic_file.h"
#include "seanav/core/csv.h"
#include "seanav/core/estimate.h"
#include "seanav/core/version.h"

namespace seanav::app {

/// "seanav X.Y.Z (Ceres A.B.C, Eigen D.E.F)": what --version prints.
inline std::string ProgramVersion() {
  return std::string("seanav ") + Version() + " (Ceres " + CERES_VERSION_STRING + ", Eigen " +
         std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + ")";
}

/// Where data/ is looked for, in order: ./data, the source tree's data/ (for a build tree), the
/// installed share/seanav.
inline std::vector<std::string> DataDirs(const std::string& sub) {
  std::vector<std::string> d{"data/" + sub};
#ifdef SEANAV_SOURCE_DATA_DIR
  d.push_back(std::string(SEANAV_SOURCE_DATA_DIR) + "/" + sub);
#endif
#ifdef SEANAV_INSTALL_DATA_DIR
  d.push_back(std::string(SEANAV_INSTALL_DATA_DIR) + "/" + sub);
#endif
  return d;
}

/// A plot script: benchmarks/scripts/NAME in the source tree, or share/seanav/scripts/NAME when
/// installed; "" if neither exists.
inline std::string FindScript(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> where{fs::path("benchmarks/scripts") / name};
#ifdef SEANAV_SOURCE_DATA_DIR
  where.push_back(fs::path(SEANAV_SOURCE_DATA_DIR) / ".." / "benchmarks" / "scripts" / name);
#endif
#ifdef SEANAV_INSTALL_DATA_DIR
  where.push_back(fs::path(SEANAV_INSTALL_DATA_DIR) / "scripts" / name);
#endif
  for (const fs::path& p : where)
    if (fs::exists(p)) return p.string();
  return {};
}

/// Parses the command line (with optional positional arguments) and handles --help and --version.
/// Returns -1 to go on, or the exit code: 0 after help or version, 2 after a usage error (said
/// on stderr with a pointer to --help).
inline int ParseCommandLine(
    const char* program, int argc, char** argv,
    const boost::program_options::options_description& opts,
    boost::program_options::variables_map* vm,
    const boost::program_options::positional_options_description* positional = nullptr) {
  namespace po = boost::program_options;
  try {
    po::command_line_parser parser(argc, argv);
    parser.options(opts);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), *vm);
    po::notify(*vm);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n(see " << program << " --help)\n";
    return 2;
  }
  if (vm->count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (vm->count("version")) {
    std::cout << ProgramVersion() << "\n";
    return 0;
  }
  return -1;
}

/// Estimator options from a YAML file: a mapping NAME: VALUE of scalars, or an options.yaml that
/// seanav-run wrote (its `options` mapping; its `estimator` must then be `estimator`). Throws
/// DataError naming the file and line for anything else (the option names and values are
/// checked by the estimator).
inline OptionValues ReadOptionsFile(const std::string& path, const std::string& estimator) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw DataError(path + ": cannot open the options file");
  } catch (const YAML::ParserException& e) {
    throw DataError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  OptionValues v;
  if (root.IsNull()) return v;  // an empty file: no options
  if (!root.IsMap()) throw DataError(path + ": expected a mapping of option names to values");
  if (root["options"] && root["options"].IsMap()) {  // a record written by seanav-run
    const YAML::Node e = root["estimator"];
    if (e && e.IsScalar() && e.Scalar() != estimator)
      throw DataError(path + ":" + std::to_string(e.Mark().line + 1) + ": the options are for '" +
                      e.Scalar() + "', not '" + estimator + "'");
    root = root["options"];
  }
  for (const auto& kv : root) {
    if (!kv.first.IsScalar())
      throw DataError(path + ":" + std::to_string(kv.first.Mark().line + 1) +
                      ": expected an option name, got a list or a mapping");
    if (!kv.second.IsScalar())
      throw DataError(path + ":" + std::to_string(kv.second.Mark().line + 1) + ": option '" +
                      kv.first.Scalar() + "': expected a single value");
    v.emplace_back(kv.first.Scalar(), kv.second.Scalar());
  }
  return v;
}

/// options.yaml beside an output: the estimator, the data set, the program's version and every
/// option's value (defaults included), in a form --options reads back.
inline void WriteOptionsRecord(const std::string& path, const std::string& estimator,
                               const std::string& dataset, const OptionValues& options) {
  YAML::Emitter em;
  em << YAML::Comment(
      "seanav-run: the estimator and every option it ran with. The mapping under "
      "'options' can be given back with --options.");
  em << YAML::BeginMap << YAML::Key << "estimator" << YAML::Value << estimator;
  em << YAML::Key << "dataset" << YAML::Value << dataset;
  em << YAML::Key << "version" << YAML::Value << ProgramVersion();
  em << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const auto& kv : options) em << YAML::Key << kv.first << YAML::Value << kv.second;
  em << YAML::EndMap << YAML::EndMap;
  WriteFileAtomically(path, std::string(em.c_str()) + "\n");
}

#ifdef SEANAV_PLOT_PYTHON
/// Runs `script_name ARG` with Debian's python3 (which has matplotlib; the first python3 on PATH
/// may not). Returns false, having said why on stderr, if the script is missing or fails;
/// `what_stands` tells the user what was still written.
inline bool RunPlotScript(const char* program, const std::string& script_name,
                          const std::string& arg, const std::string& what_stands) {
  const std::string script = FindScript(script_name);
  if (script.empty()) {
    std::fprintf(stderr, "%s: %s not found; the figure is skipped. %s\n", program,
                 script_name.c_str(), what_stands.c_str());
    return false;
  }
  std::fflush(stdout);  // our output before the script's
  const std::string cmd = std::string(SEANAV_PLOT_PYTHON) + " '" + script + "' '" + arg + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr,
                 "%s: the figure failed (%s); it needs python3-matplotlib, which scripts/setup.sh "
                 "installs. %s\n",
                 program, cmd.c_str(), what_stands.c_str());
    return false;
  }
  return true;
}
#endif

}  // namespace seanav::app
