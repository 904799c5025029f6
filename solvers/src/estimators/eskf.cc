// `eskf`: the full error-state filter (solvers/eskf.h): WGS-84, lever arm, Joseph update,
// position and velocity, chi-square gate.
#include "estimators.h"

namespace seanav::estimators {

EstimatorInfo Eskf() {
  return FilterEstimatorInfo(
      "eskf",
      "15-state error-state EKF: WGS-84, lever arm, Joseph update, every measurement kind, "
      "chi-square gate",
      EskfOptions());
}

}  // namespace seanav::estimators
