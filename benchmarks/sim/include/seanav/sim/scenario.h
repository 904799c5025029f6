// Scenario files (data/scenarios/*.yaml): a voyage, its Earth model and its sensors' set-up.
// The format is documented in docs/voyages.md; a reader error names the file, the line and
// what was expected, and unknown keys are errors (a typo never silently falls back to a default).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/noise.h"
#include "seanav/sim/sensors.h"
#include "seanav/sim/voyage.h"
#include "seanav/sim/waves.h"

namespace seanav::sim {

/// A simulated series of a registered measurement kind (scenario key `measurements`): the
/// simulator evaluates the kind's model at the truth and adds white Gaussian noise.
struct SimulatedSeries {
  std::string kind;           ///< a registered kind (core/measurement.h)
  MeasurementParams params;   ///< its model's parameters
  double rate_hz = 1.0;       ///< rows per second
  double time_offset = 0.0;   ///< s: the first row at t0 + time_offset + 1/rate, in [0, 1/rate)
  std::vector<double> sigma;  ///< 1-sigma per component, in the components' units
  double latency = 0.0;       ///< s: a row stamped t measures the truth at t - latency (told)
};

struct Scenario {
  std::string name;  ///< from the file (should match the file's stem; not checked)
  /// The key every random stream is derived from (StreamSeed), "" = name. Two scenarios with
  /// the same seed_name, voyage and sensors draw the same errors for one seed, so their runs
  /// pair seed by seed: e.g. a voyage with GNSS outliers against the same voyage without.
  std::string seed_name;
  std::string description;  ///< one or two sentences
  std::string excites;      ///< what the manoeuvres make observable (heading needs turns etc.)
  std::string source;       ///< the file it came from ("" if built in code)
  EarthModelOptions
      earth;  ///< flat or WGS-84; earth.origin: where the rotation centre's track starts
  double start_time = 0.0;       ///< s, time of the initial state
  double initial_speed = 0.0;    ///< m/s
  double initial_heading = 0.0;  ///< rad
  double imu_rate_hz = 100.0;
  /// Terms of the grade's realistic part switched off (scenario key imu.realistic_off; names
  /// from RealisticTermNames(), docs/sensors.md): an error budget, one term at a time.
  std::vector<std::string> realistic_off;
  GnssSetup gnss;  ///< receiver: rate, lever arm, nominal sigmas (as in the data set)
  GnssErrorParams
      gnss_errors;  ///< realistic-mode GNSS errors and outages (scenario key gnss.errors)
  std::vector<ImuFaultSpec> imu_faults;  ///< realistic mode only (scenario key imu_faults)
  InitialSigmas initial_sigma;
  std::vector<Segment> segments;
  bool has_waves = false;       ///< a sea_state block was given
  SeaState sea;                 ///< wave motion (docs/waves.md)
  std::uint64_t wave_seed = 0;  ///< the wave realization: part of the voyage, the same in every run
  Eigen::Vector3d imu_offset_b =
      Eigen::Vector3d::Zero();  ///< IMU from the rotation centre (m, in b)

  std::vector<SimulatedSeries> measurements;  ///< further sensors (docs/measurements.md)

  std::string Validate() const;  ///< empty if valid
  /// The key of the random streams: seed_name, or name when it is empty.
  const std::string& StreamKey() const { return seed_name.empty() ? name : seed_name; }
  /// The voyage (throws std::invalid_argument for an invalid segment).
  Voyage MakeVoyage() const { return Voyage(initial_speed, initial_heading, segments); }
};

/// A scenario file error: what() is "file:line: message".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a scenario file. Throws ScenarioError.
Scenario LoadScenario(const std::string& path);

/// Resolves a scenario argument: an existing path, or a name looked up as NAME.yaml in the given
/// directories (in order). Throws ScenarioError listing where it looked.
std::string FindScenario(const std::string& name_or_path, const std::vector<std::string>& dirs);

}  // namespace seanav::sim
