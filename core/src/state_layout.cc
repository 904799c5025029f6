#include "seanav/core/state_layout.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "seanav/core/error_state.h"

namespace seanav {

const std::vector<CalibrationBlockInfo>& CalibrationBlocks() {
  // The order is the state's (docs/conventions.md, "Calibration blocks"); appending a block keeps
  // every earlier offset.
  static const std::vector<CalibrationBlockInfo> blocks = {
      {"gyro_scale", 3, "1", "x, y, z", "gyro scale-factor errors dK (the paper's 1 + dK)"},
      {"accel_scale", 3, "1", "x, y, z", "accelerometer scale-factor errors dK"},
      {"gyro_misalignment", 6, "rad", "xy, xz, yx, yz, zx, zy",
       "gyro cross-axis terms: the off-diagonal elements of the gyro's N, row then column"},
      {"accel_misalignment", 6, "rad", "xy, xz, yx, yz, zx, zy",
       "accelerometer cross-axis terms: the off-diagonal elements of the paper's N"},
      {"gyro_g_sensitivity", 9, "(rad/s)/(m/s^2)", "xx, xy, xz, yx, yy, yz, zx, zy, zz",
       "gyro g-sensitivity: the paper's S, row-major"},
      {"lever_arm", 3, "m", "forward, right, down",
       "correction to the GNSS antenna's lever arm the data set records, in the body frame "
       "(b: FRD)"},
      {"time_offset", 1, "s", "dt",
       "correction to the IMU-GNSS time offset the data set applied: added to the IMU's stamps "
       "to put them on the sensors' time (as a log config's imu.time_offset_s)"},
  };
  return blocks;
}

const CalibrationBlockInfo* FindCalibrationBlock(const std::string& name) {
  for (const CalibrationBlockInfo& b : CalibrationBlocks())
    if (name == b.name) return &b;
  return nullptr;
}

namespace {

std::string CalibrationList() {
  std::string s;
  for (const CalibrationBlockInfo& b : CalibrationBlocks())
    s += (s.empty() ? "" : ", ") + std::string(b.name);
  return s;
}

}  // namespace

StateLayout::StateLayout() {
  blocks_ = {{"position", kPos, 3},
             {"velocity", kVel, 3},
             {"attitude", kAtt, 3},
             {"gyro_bias", kBg, 3},
             {"accel_bias", kBa, 3}};
  dim_ = kErrorStateDim;
}

StateLayout::StateLayout(const std::vector<std::string>& calibration) : StateLayout() {
  std::set<std::string> asked;
  for (const std::string& n : calibration) {
    if (!FindCalibrationBlock(n))
      throw std::invalid_argument(
          "'" + n + "' is not a calibration block (blocks: " + CalibrationList() + ")");
    if (!asked.insert(n).second)
      throw std::invalid_argument("calibration block '" + n + "' named twice");
  }
  for (const CalibrationBlockInfo& b : CalibrationBlocks()) {
    if (!asked.count(b.name)) continue;
    blocks_.push_back({b.name, dim_, b.size});
    dim_ += b.size;
  }
}

std::vector<std::string> StateLayout::CalibrationNames() const {
  std::vector<std::string> out;
  for (std::size_t i = 5; i < blocks_.size(); ++i) out.push_back(blocks_[i].name);
  return out;
}

bool StateLayout::Has(const std::string& name) const {
  return std::any_of(blocks_.begin(), blocks_.end(),
                     [&](const StateBlock& b) { return b.name == name; });
}

const StateBlock& StateLayout::Block(const std::string& name) const {
  for (const StateBlock& b : blocks_)
    if (b.name == name) return b;
  std::string have;
  for (const StateBlock& b : blocks_) have += (have.empty() ? "" : ", ") + b.name;
  throw std::out_of_range("no block '" + name + "' in this state (blocks: " + have + ")");
}

std::string StateLayout::Describe() const {
  std::ostringstream o;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const StateBlock& b = blocks_[i];
    o << (i ? ", " : "") << b.name << ' ' << b.offset;
    if (b.size > 1) o << '-' << b.offset + b.size - 1;
  }
  return o.str();
}

bool StateLayout::operator==(const StateLayout& o) const {
  if (dim_ != o.dim_ || blocks_.size() != o.blocks_.size()) return false;
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i].name != o.blocks_[i].name) return false;
  return true;
}

void CalibrationProcess::Discretize(double dt, double sigma, double* phi, double* q) const {
  if (IsConstant()) {
    *phi = 1.0;
    *q = 0.0;
    return;
  }
  *phi = std::exp(-dt / tau);
  // 1 - phi^2 = -expm1(-2 dt / tau), without the cancellation at dt << tau.
  *q = sigma * sigma * -std::expm1(-2.0 * dt / tau);
}

std::string CalibrationProcess::Validate() const {
  if (!(tau > 0.0)) return "a Gauss-Markov correlation time must be > 0 s (or inf: a constant)";
  return {};
}

std::vector<double> CalibrationPriorSigma(const std::string& block, const ImuUnmodelledErrors& u) {
  const CalibrationBlockInfo* info = FindCalibrationBlock(block);
  if (!info)
    throw std::invalid_argument("'" + block +
                                "' is not a calibration block (blocks: " + CalibrationList() + ")");
  double s = 0.0;
  if (block == "gyro_scale") s = u.gyro_scale;
  if (block == "accel_scale") s = u.accel_scale;
  if (block == "gyro_misalignment") s = u.gyro_misalignment;
  if (block == "accel_misalignment") s = u.accel_misalignment;
  if (block == "gyro_g_sensitivity") s = u.gyro_g_sensitivity;
  if (!(s > 0.0)) return {};
  return std::vector<double>(static_cast<std::size_t>(info->size), s);
}

ImuUnmodelledErrors WithoutEstimated(const ImuUnmodelledErrors& u, const StateLayout& layout) {
  ImuUnmodelledErrors out = u;
  if (layout.Has("gyro_scale")) out.gyro_scale = 0.0;
  if (layout.Has("accel_scale")) out.accel_scale = 0.0;
  if (layout.Has("gyro_misalignment")) out.gyro_misalignment = 0.0;
  if (layout.Has("accel_misalignment")) out.accel_misalignment = 0.0;
  if (layout.Has("gyro_g_sensitivity")) out.gyro_g_sensitivity = 0.0;
  return out;
}

}  // namespace seanav
