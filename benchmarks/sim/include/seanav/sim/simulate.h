// The simulator: a scenario, an IMU grade and a seed give a data set, the same bytes on every
// machine (docs/voyages.md, docs/sensors.md).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/truth.h"

namespace seanav::sim {

struct SimulationOptions {
  std::string imu_grade = "industrial";  ///< ImuGradeNames()
  std::string model =
      "matched";           ///< "matched" (the estimators' model), "realistic" or "calibration" (the
                           ///< model of the estimators' calibration states; docs/sensors.md)
  std::uint64_t seed = 0;  ///< run index: with the scenario name it seeds every stream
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
/// GNSS outliers (realistic mode): which fixes, and their offsets. Apart from the other GNSS
/// errors so that outliers on or off leave every other draw as it was.
inline constexpr const char* kStreamGnssOutliers = "gnss_outliers";
inline constexpr const char* kStreamInitial = "initial";

/// What a simulation computes that does not depend on the seed: the voyage's truth and the
/// perfect IMU rows (the expensive part under waves). Monte-Carlo runs of one scenario share
/// one cache and only draw their errors. Not thread-safe (memoized truth states).
class VoyageCache {
 public:
  explicit VoyageCache(const Scenario& scenario);
  const Scenario& scenario() const { return scenario_; }
  const Truth& truth() const { return truth_; }
  TimeNs dt() const { return dt_; }  ///< IMU row interval (ns)
  /// Perfect IMU rows: row k (k >= 1) covers (t0 + (k-1) dt, t0 + k dt].
  const std::vector<ImuSample>& perfect_imu() const { return imu_; }
  /// The truth at t, memoized.
  const TruthState& At(TimeNs t) const;

 private:
  Scenario scenario_;
  Truth truth_;
  TimeNs dt_;
  std::vector<ImuSample> imu_;
  mutable std::unordered_map<TimeNs, TruthState> states_;
};

/// Simulates a data set. Throws std::invalid_argument for invalid scenarios or options.
Dataset Simulate(const Scenario& scenario, const SimulationOptions& options);
/// The same from a cache of the scenario (the same bytes as without it).
Dataset Simulate(const VoyageCache& cache, const SimulationOptions& options);

/// The truth generator of a scenario (the voyage started at its origin and start time).
Truth MakeTruth(const Scenario& scenario);

}  // namespace seanav::sim
