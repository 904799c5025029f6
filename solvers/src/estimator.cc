// The registry of estimators: one line each. The estimators themselves live in
// solvers/src/estimators/, one file each (docs/estimators.md, "Adding an estimator").
#include "seanav/solvers/estimator.h"

#include <sstream>
#include <stdexcept>

#include "estimators/estimators.h"

namespace seanav {

const std::vector<EstimatorInfo>& Estimators() {
  static const std::vector<EstimatorInfo> list = {
      estimators::Ins(),           estimators::GnssOnly(), estimators::PaperEkf(),
      estimators::Eskf(),          estimators::Rts(),      estimators::WindowSmoother(),
      estimators::BatchSmoother(), estimators::Crlb(),
  };
  return list;
}

std::unique_ptr<Estimator> MakeEstimator(const std::string& name, const OptionValues& options) {
  for (const EstimatorInfo& e : Estimators())
    if (e.name == name) {
      try {
        return e.make(options);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument("estimator " + name + ": " + err.what());
      }
    }
  std::ostringstream o;
  o << "unknown estimator '" << name << "' (known:";
  for (const EstimatorInfo& e : Estimators()) o << ' ' << e.name;
  o << ")";
  throw std::invalid_argument(o.str());
}

}  // namespace seanav
