// One estimator interface for every filter and smoother (docs/estimators.md): a data set in, a
// Trajectory (core/estimate.h) out, with named options. Each estimator lives in its own file
// under solvers/src/estimators/; solvers/src/estimator.cc only registers them, one line each.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/estimate.h"
#include "seanav/solvers/options.h"

namespace seanav {

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string name() const = 0;
  /// Runs over the whole data set. Throws std::invalid_argument for unusable input. The
  /// trajectory's `options` are options().
  virtual Trajectory Run(const Dataset& data) const = 0;
  /// Every option this estimator runs with (defaults included), as text.
  virtual OptionValues options() const = 0;
};

struct EstimatorInfo {
  std::string name;
  std::string description;
  /// The estimator's options with their defaults, types, units, ranges and help.
  std::function<std::vector<OptionInfo>()> options;
  /// Makes the estimator with these option values (the rest at their defaults). Throws
  /// std::invalid_argument for an unknown key (naming the known ones) or an invalid value.
  std::function<std::unique_ptr<Estimator>(const OptionValues&)> make;
};

/// All registered estimators, in a stable order.
const std::vector<EstimatorInfo>& Estimators();
/// Throws std::invalid_argument naming the known estimators for an unknown name, or for bad
/// options (see EstimatorInfo::make).
std::unique_ptr<Estimator> MakeEstimator(const std::string& name, const OptionValues& options = {});

}  // namespace seanav
