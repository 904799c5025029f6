// The extensible error state (docs/conventions.md, "Calibration blocks"): the 15 navigation and
// bias elements of core/error_state.h, then the calibration blocks an estimator is asked to
// estimate, always in one fixed order, each found by name (StateLayout::Offset("lever_arm")),
// never by number. Every calibration block is Euclidean: its error is true minus estimate and
// its retraction is addition.
//
// Each block is a random constant or a first-order Gauss-Markov process (CalibrationProcess). Its
// prior comes from the data set where it records one (the imu.unmodelled sigmas the simulator
// drew from, or a log's config states: CalibrationPriorSigma), else from the estimator's options.
// What is estimated is no longer honest noise: WithoutEstimated removes it from the unmodelled
// errors, so the noise mapping (core/noise.h) applies only to the terms left out.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "seanav/core/noise.h"

namespace seanav {

/// One kind of calibration block.
struct CalibrationBlockInfo {
  const char* name;      ///< as options, files and StateLayout name it
  int size;              ///< elements
  const char* unit;      ///< of each element
  const char* elements;  ///< what the elements are, in order
  const char* what;      ///< one line
};

/// Every calibration block, in the state's order after the 15 navigation and bias elements.
const std::vector<CalibrationBlockInfo>& CalibrationBlocks();
/// The block of that name, or null.
const CalibrationBlockInfo* FindCalibrationBlock(const std::string& name);

/// A block placed in a state: elements [offset, offset + size).
struct StateBlock {
  std::string name;
  int offset = 0;
  int size = 0;
};

class StateLayout {
 public:
  /// The 15 navigation and bias elements alone: position, velocity, attitude, gyro_bias,
  /// accel_bias (core/error_state.h's kPos ... kBa).
  StateLayout();
  /// The 15, then these calibration blocks in CalibrationBlocks()' order, whatever order they
  /// are given in. Throws std::invalid_argument for a name that is not a calibration block
  /// (listing those that are) or a block named twice.
  explicit StateLayout(const std::vector<std::string>& calibration);

  int dim() const { return dim_; }
  /// Every block, navigation ones first, in state order.
  const std::vector<StateBlock>& blocks() const { return blocks_; }
  /// The calibration blocks' names, in state order.
  std::vector<std::string> CalibrationNames() const;
  bool Has(const std::string& name) const;
  /// Throws std::out_of_range naming the blocks this state has.
  const StateBlock& Block(const std::string& name) const;
  int Offset(const std::string& name) const { return Block(name).offset; }
  int Size(const std::string& name) const { return Block(name).size; }
  /// "position 0-2, velocity 3-5, ..., lever_arm 15-17" (inclusive element ranges).
  std::string Describe() const;

  bool operator==(const StateLayout& o) const;
  bool operator!=(const StateLayout& o) const { return !(*this == o); }

 private:
  std::vector<StateBlock> blocks_;
  int dim_ = 0;
};

/// How a calibration block evolves between t and t + dt, per element: a random constant
/// (tau = +inf: x' = 0), or a first-order Gauss-Markov process of correlation time tau (s),
/// x' = -x / tau + w, whose steady-state 1-sigma is the prior's, so that the process keeps the
/// prior's spread. Exact discretization (Brown and Hwang 2012, Sec. 4.2; Groves 2013, Sec.
/// 3.4.3): x(t + dt) = phi x(t) + w_k, phi = exp(-dt / tau), var(w_k) = sigma^2 (1 - phi^2).
struct CalibrationProcess {
  double tau = std::numeric_limits<double>::infinity();  ///< s; +inf: a random constant
  bool IsConstant() const { return !(tau < std::numeric_limits<double>::infinity()); }
  /// phi and the variance of w_k over dt (s) for an element of steady-state 1-sigma `sigma`.
  void Discretize(double dt, double sigma, double* phi, double* q) const;
  std::string Validate() const;  ///< empty if tau > 0 (or +inf)
};

/// The prior 1-sigma per element of an IMU calibration block from the unmodelled errors a data
/// set records (the same magnitude for every element, as ImuUnmodelledErrors states it):
/// gyro_scale and accel_scale from the scale-factor errors, gyro_misalignment and
/// accel_misalignment from the cross-axis terms, gyro_g_sensitivity from S_g. Empty for the
/// blocks no data set records (lever_arm, time_offset: the estimator's options give them) or if
/// the data set states 0. Throws std::invalid_argument for an unknown block.
std::vector<double> CalibrationPriorSigma(const std::string& block, const ImuUnmodelledErrors& u);

/// The unmodelled errors left once `layout`'s calibration blocks are estimated: each estimated
/// IMU block's term set to 0 (gyro_scale: gyro_scale, ..., gyro_g_sensitivity:
/// gyro_g_sensitivity), the rest as they were (the bias instabilities and the vertical coupling
/// are no block of their own).
ImuUnmodelledErrors WithoutEstimated(const ImuUnmodelledErrors& u, const StateLayout& layout);

}  // namespace seanav
