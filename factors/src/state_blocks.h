// Internal to seanav::factors: one smoother state read from its five parameter blocks (p_w,
// q_wb, v_w, b_g, b_a; docs/preintegration.md), as every state factor takes them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "seanav/core/state.h"

namespace seanav::factors::internal {

/// p[0..4] are the blocks. The quaternion is normalized so that the residual does not depend on
/// its scale (Ceres' numeric probes leave the unit sphere); the manifold keeps it unit in a solve.
inline ImuState StateFromBlocks(double const* const* p) {
  ImuState s;
  s.p_w = Eigen::Map<const Eigen::Vector3d>(p[0]);
  s.q_wb = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(p[1])).normalized();
  s.v_w = Eigen::Map<const Eigen::Vector3d>(p[2]);
  s.bias.gyro = Eigen::Map<const Eigen::Vector3d>(p[3]);
  s.bias.accel = Eigen::Map<const Eigen::Vector3d>(p[4]);
  return s;
}

}  // namespace seanav::factors::internal
