// The error-state filter as an estimator: the engine behind ins, paper_ekf and eskf (each a
// preset, in its own file).
#include <memory>
#include <stdexcept>
#include <utility>

#include "estimators.h"

namespace seanav::estimators {
namespace {

class FilterEstimator : public Estimator {
 public:
  FilterEstimator(std::string name, FilterOptions o) : name_(std::move(name)), o_(std::move(o)) {}
  std::string name() const override { return name_; }
  OptionValues options() const override { return FilterOptionValues(o_); }
  Trajectory Run(const Dataset& d) const override {
    Trajectory t = RunFilter(d, o_);
    t.estimator = name_;
    t.options = options();
    return t;
  }

 private:
  std::string name_;
  FilterOptions o_;
};

}  // namespace

FilterOptions FilterOptionsWith(const FilterOptions& preset, const OptionValues& values) {
  FilterOptions o = preset;
  OptionTable t;
  BindFilterOptions(&o, &t);
  t.Set(values);
  if (const std::string e = o.Validate(); !e.empty()) throw std::invalid_argument("options: " + e);
  return o;
}

OptionValues FilterOptionValues(FilterOptions o) {
  OptionTable t;
  BindFilterOptions(&o, &t);
  return t.Values();
}

EstimatorInfo FilterEstimatorInfo(const std::string& name, const std::string& description,
                                  const FilterOptions& preset) {
  return {name, description,
          [preset] {
            FilterOptions o = preset;
            OptionTable t;
            BindFilterOptions(&o, &t);
            return t.List();
          },
          [name, preset](const OptionValues& values) -> std::unique_ptr<Estimator> {
            return std::make_unique<FilterEstimator>(name, FilterOptionsWith(preset, values));
          }};
}

}  // namespace seanav::estimators
