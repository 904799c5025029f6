// Our attitude manifold for Ceres: unit quaternion, full-angle tangent, perturbed on the RIGHT
// (body side), as docs/conventions.md fixes for every smoother:
//   Plus(q, d)  = q * Exp(d)          (d in rad, in the body frame b of q = q_xb)
//   Minus(y, x) = Log(x^-1 * y)     (angle in [0, 2 pi): q and -q are kept apart, as Ceres'
//                                    invariant Plus(x, Minus(y, x)) == y requires)
// Ceres' own EigenQuaternionManifold perturbs on the left with a half-angle tangent, so its
// covariances are a quarter of ours and live in the other frame: we do not use it.
//
// Parameter block layout: Eigen's coefficient order [qx, qy, qz, qw], so the block can be mapped
// with Eigen::Map<Eigen::Quaterniond>. (Files write qw, qx, qy, qz.)
#pragma once

#include <ceres/manifold.h>

namespace seanav::factors {

class RightQuaternionManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  /// 4x3 row-major: d Plus(x, d) / d d at d = 0 = 1/2 [qw I + [qv]x ; -qv^T].
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  /// 3x4 row-major: d Minus(y, x) / d y at y = x = 2 [qw I - [qv]x , -qv].
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace seanav::factors
