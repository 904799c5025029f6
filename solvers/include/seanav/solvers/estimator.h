// One estimator interface for every filter and smoother (docs/estimators.md): a data set in, a
// Trajectory (core/estimate.h) out. New estimators register one line in estimator.cc.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"

namespace seanav {

/// Options every estimator understands.
struct EstimatorOptions {
  bool dense_output = false;  ///< also output the state at every IMU row (no covariance)
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string name() const = 0;
  /// Runs over the whole data set. Throws std::invalid_argument for unusable input.
  virtual Trajectory Run(const Dataset& data) const = 0;
};

struct EstimatorInfo {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Estimator>(const EstimatorOptions&)> make;
};

/// All registered estimators, in a stable order.
const std::vector<EstimatorInfo>& Estimators();
/// Throws std::invalid_argument naming the known estimators for an unknown name.
std::unique_ptr<Estimator> MakeEstimator(const std::string& name,
                                         const EstimatorOptions& options = {});

}  // namespace seanav
