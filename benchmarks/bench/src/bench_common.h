// What the bench's sources share: the simulated runs (runner.cc), the real logs (real_logs.cc)
// and the reports (results.cc) write results.json the same way and time runs the same way.
#pragma once

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/eval/consistency.h"

namespace seanav::bench {

inline constexpr double kRadToDeg = 180.0 / M_PI;

/// CPU seconds of the calling thread (a run is single-threaded; jobs run side by side).
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A name part no other thread or run of this process picks: the thread's id and the clock, hex.
inline std::string UniqueSuffix() {
  std::ostringstream s;
  s << std::hex << std::hash<std::thread::id>{}(std::this_thread::get_id()) << "."
    << std::chrono::steady_clock::now().time_since_epoch().count();
  return s.str();
}

/// The data set as the estimators see it from its files, as seanav-run would (the files' decimal
/// text rounds some values in the last digit): written to `dir` and read back. `dir` is removed
/// if either fails; otherwise it is the caller's.
inline Dataset ThroughFiles(const Dataset& d, const std::filesystem::path& dir) {
  try {
    WriteDataset(d, dir.string());
    return ReadDataset(dir.string());
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
}

/// A number, or null where it is not finite (JSON has no NaN or inf).
inline nlohmann::json Num(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// An estimator's innovations: {"rejected": gate refusals, "reacquisitions": count, "nis": one
/// {kind, dof, count, rejected, mean, frac_inside[, white_frac]} per kind (eval::ComputeNis)}.
/// `whiteness`: also the share of autocorrelation lags in the white band (the real logs' check).
inline nlohmann::json InnovationSummary(const Trajectory& t, bool whiteness) {
  std::size_t rejected = 0, reacquired = 0;
  for (const Innovation& in : t.innovations) {
    rejected += in.rejected;
    reacquired += in.reacquire_scale > 0.0;
  }
  nlohmann::json nis = nlohmann::json::array();
  if (!t.innovations.empty())
    for (const eval::NisKindResult& k : eval::ComputeNis(t.innovations).kinds) {
      nlohmann::json j = {{"kind", k.kind},          {"dof", k.dof},
                          {"count", k.count},        {"rejected", k.rejected},
                          {"mean", Num(k.mean_nis)}, {"frac_inside", Num(k.frac_inside)}};
      if (whiteness) j["white_frac"] = Num(k.whiteness.frac_inside);
      nis.push_back(j);
    }
  return {{"rejected", rejected}, {"reacquisitions", reacquired}, {"nis", nis}};
}

}  // namespace seanav::bench
