// `paper_ekf`: the paper's loosely coupled EKF as published (solvers/eskf.h, PaperEkfOptions):
// flat-Earth NED, 1 Hz position updates, first-order propagation at every IMU row,
// P = (I - K H) P, no gate, no lever arm.
#include "estimators.h"

namespace seanav::estimators {

EstimatorInfo PaperEkf() {
  return FilterEstimatorInfo(
      "paper_ekf",
      "the paper's loosely coupled EKF: flat-Earth NED, 1 Hz position updates, P = (I - K H) P",
      PaperEkfOptions());
}

}  // namespace seanav::estimators
