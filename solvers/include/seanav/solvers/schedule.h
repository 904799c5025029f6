// The measurement schedule every estimator shares: what a data set gives the filter's updates
// and the smoothers' factors alike (docs/measurements.md), so that filter and smoother see the
// same data.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/measurement.h"
#include "seanav/solvers/common_options.h"

namespace seanav {

struct ScheduledMeasurement {
  const MeasurementModel* model = nullptr;
  Measurement m;
  /// Empty, or the covariance for the gain (ErrorStateFilter::Update's R_gain) and the smoothers'
  /// factors: GNSS fixes with a correlated error under unmodelled_noise.
  Eigen::MatrixXd R_gain;
  /// Its time lies in a still window (rest windows are still: DetectRest, AidingSeries;
  /// FilterOptions::hold_heading_at_rest).
  bool still = false;
  /// An aiding row (AidingSeries: the platform's motion, not a sensor): never re-acquired.
  bool aiding = false;
};

/// The measurements a data set gives an estimator with these options, in time order of validity
/// (stamp minus latency; stable: a fix's position before its velocity): GNSS position (with the
/// lever arm unless use_lever_arm is off), velocity (when the data set has it, at its own
/// latency), every further series through its registered kind (throws std::invalid_argument for
/// a kind that is not registered), and the aiding rows of options.aiding (AidingSeries). Each
/// entry's model is owned by `models`. Measurements at or before the initial time are left out.
std::vector<ScheduledMeasurement> ScheduleMeasurements(
    const Dataset& d, const CommonOptions& options, const EarthModel& earth,
    std::vector<std::unique_ptr<MeasurementModel>>* models);

}  // namespace seanav
