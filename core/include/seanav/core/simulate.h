// The simulator: a scenario, an IMU grade and a seed give a data set, the same bytes on every
// machine (docs/voyages.md, docs/sensors.md).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "seanav/core/dataset.h"
#include "seanav/core/scenario.h"
#include "seanav/core/truth.h"

namespace seanav {

struct SimulationOptions {
  std::string imu_grade = "industrial";  ///< ImuGradeNames()
  std::string model = "matched";         ///< "matched" (the estimators' model); "realistic" not built yet
  std::uint64_t seed = 0;                ///< run index: with the scenario name it seeds every stream
  /// Rate of truth.csv rows (Hz); must divide the IMU rate. 0 = the IMU rate.
  double truth_rate_hz = 10.0;
  /// Perturb the initial estimate by its sigmas (true for Monte Carlo; false starts at the truth).
  bool perturb_initial = true;
  /// Called with the fraction done, about every 1% (may be empty).
  std::function<void(double)> progress;

  std::string Validate() const;
};

/// The random stream names (one generator per sensor and run).
inline constexpr const char* kStreamImu = "imu";
inline constexpr const char* kStreamGnss = "gnss";
inline constexpr const char* kStreamInitial = "initial";

/// Simulates a data set. Throws std::invalid_argument for invalid scenarios or options.
Dataset Simulate(const Scenario& scenario, const SimulationOptions& options);

/// The truth generator of a scenario (the voyage started at its origin and start time).
Truth MakeTruth(const Scenario& scenario);

}  // namespace seanav
