// Internal: one function per estimator, each in its own file of this folder; estimator.cc lists
// them. A new estimator adds a file here and one line there.
#pragma once

#include "seanav/solvers/eskf.h"
#include "seanav/solvers/estimator.h"

namespace seanav::estimators {

EstimatorInfo Ins();             // ins.cc
EstimatorInfo GnssOnly();        // gnss.cc
EstimatorInfo PaperEkf();        // paper_ekf.cc
EstimatorInfo Eskf();            // eskf.cc
EstimatorInfo Rts();             // rts.cc
EstimatorInfo BatchSmoother();   // smoothers.cc
EstimatorInfo WindowSmoother();  // smoothers.cc
EstimatorInfo Crlb();            // smoothers.cc

/// The info of an estimator built on the error-state filter with a preset (ins, paper_ekf,
/// eskf): its options are BindFilterOptions' with the preset's defaults.
EstimatorInfo FilterEstimatorInfo(const std::string& name, const std::string& description,
                                  const FilterOptions& preset);

/// The preset with these values set and validated; throws std::invalid_argument.
FilterOptions FilterOptionsWith(const FilterOptions& preset, const OptionValues& values);
/// Every bound option of `o` as text.
OptionValues FilterOptionValues(FilterOptions o);

}  // namespace seanav::estimators
