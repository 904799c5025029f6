// Estimator options as named, typed, validated values (docs/estimators.md, "Options"): what
// `seanav-run --set key=value` and `--options FILE.yaml` reach, what `seanav-run --list` prints,
// and what is recorded beside every output.
//
// An estimator binds the fields of its options struct to an OptionTable once; the table then
// parses text into them (strictly: the whole text, in range, or an error naming the key and what
// was expected) and writes their values back as text. Unknown keys are refused with the list of
// known ones.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "seanav/core/estimate.h"    // OptionValues
#include "seanav/core/imu_faults.h"  // ImuGapOptions

namespace seanav {

/// What the table says of one option.
struct OptionInfo {
  std::string name;
  std::string type;   ///< "bool", "number", "integer" or "a|b|c" (the choices)
  std::string unit;   ///< e.g. "s", "rad/s/sqrt(Hz)", "" for none
  std::string range;  ///< e.g. "[0, 1)", "> 0", "" for any
  std::string help;   ///< one line
  std::string value;  ///< the current value as text (the default on a fresh table)
};

class OptionTable {
 public:
  /// true | false (also 1 | 0).
  void Bool(const std::string& name, bool* field, const std::string& help);
  /// A finite number in [lo, hi] (either end open if the flag says so; +-inf for none).
  void Number(const std::string& name, double* field, const std::string& unit,
              const std::string& help, double lo, double hi, bool lo_open = false,
              bool hi_open = false);
  /// An integer in [lo, hi] (decimal digits only).
  void Integer(const std::string& name, int* field, const std::string& help, int lo, int hi);
  /// One of `choices`; the field holds the index of the choice.
  void Choice(const std::string& name, int* field, const std::vector<std::string>& choices,
              const std::string& help);
  /// Any option, with its own parse (throws std::invalid_argument with what was expected) and
  /// print.
  void Custom(OptionInfo info, std::function<void(const std::string&)> parse,
              std::function<std::string()> print);

  /// Sets one option from text. Throws std::invalid_argument: "unknown option 'x' (options: ...)"
  /// or "option 'x': expected ..., got 'y'".
  void Set(const std::string& name, const std::string& value);
  /// Sets them in order (a later value of the same key wins).
  void Set(const OptionValues& values);
  bool Has(const std::string& name) const;

  /// Every option with its current value, in the order they were bound.
  std::vector<OptionInfo> List() const;
  /// The current values as {name, value}.
  OptionValues Values() const;

 private:
  struct Entry {
    OptionInfo info;
    std::function<void(const std::string&)> parse;
    std::function<std::string()> print;
  };
  const Entry* Find(const std::string& name) const;
  std::vector<Entry> entries_;
};

/// Parses "key=value" (the command line's --set). Throws std::invalid_argument if there is no
/// '=' or the key is empty.
std::pair<std::string, std::string> ParseOptionAssignment(const std::string& text);

/// A number as the shortest text that reads back to the same double.
std::string OptionNumberText(double x);

/// The honest noise's two time constants (docs/estimators.md, "Honest noise"), which the filters
/// and the smoothers share: unmodelled_correlation_time and bias_instability_time (s).
void BindUnmodelledTimes(double* correlation_time, double* bias_instability_time, OptionTable* t);

/// Crossing an IMU gap (core/imu_faults.h), which the filters and the smoothers share:
/// imu_gap_factor, imu_gap_rate_sigma (rad/s) and imu_gap_force_sigma (m/s^2).
void BindImuGap(ImuGapOptions* gap, OptionTable* t);

}  // namespace seanav
