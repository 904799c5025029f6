// Internal to seanav::solvers: IMU-rate output from smoothed states (rts, window, batch).
#pragma once

#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/core/imu_calibration.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/state.h"

namespace seanav::internal {

/// From each smoothed state the mechanization (mo, its earth the processing one) with that
/// state's biases (and IMU calibration, if `calibration` is given: one per state, as
/// core/imu_calibration.h corrects the rows) up to the next state, which takes over; one output
/// row at xs[0] and at every IMU row after it, appended to t->dense.
void DenseFromStates(const Dataset& d, const MechanizationOptions& mo,
                     const std::vector<NominalState>& xs, Trajectory* t,
                     const std::vector<ImuCalibration>* calibration = nullptr);

}  // namespace seanav::internal
