// `ins`: dead reckoning from the initial estimate, the paper's "INS" curve: the filter without
// updates (its covariance propagated, so NEES still means something).
#include "estimators.h"

namespace seanav::estimators {

EstimatorInfo Ins() {
  return FilterEstimatorInfo(
      "ins",
      "dead reckoning from the initial estimate (the paper's INS curve), covariance propagated",
      InsOptions());
}

}  // namespace seanav::estimators
