#include "seanav/factors/so3_manifold.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "seanav/core/so3.h"

namespace seanav::factors {

bool RightQuaternionManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  const Eigen::Map<const Eigen::Vector3d> d(delta);
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (q * so3::ExpQuat(d)).normalized();
  return true;
}

bool RightQuaternionManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
  J.topRows<3>() = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + so3::Hat(q.vec()));
  J.bottomRows<1>() = -0.5 * q.vec().transpose();
  return true;
}

bool RightQuaternionManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Map<const Eigen::Quaterniond> qy(y);
  const Eigen::Map<const Eigen::Quaterniond> qx(x);
  Eigen::Map<Eigen::Vector3d> d(y_minus_x);
  // Not folded to |d| <= pi: q and -q are different ambient points, and Ceres requires
  // Plus(x, Minus(y, x)) == y exactly, so the angle 2 atan2(|v|, w) may reach 2 pi here.
  const Eigen::Quaterniond dq = qx.conjugate() * qy;
  const double n = dq.vec().norm();
  if (dq.w() > 0.0 && n < 1e-12) {
    d = 2.0 * dq.vec() / dq.w();  // atan2(n, w) / n -> 1 / w
  } else if (n == 0.0) {
    d = Eigen::Vector3d(2.0 * M_PI, 0.0, 0.0);  // y = -x: a full turn, about any axis
  } else {
    d = 2.0 * std::atan2(n, dq.w()) / n * dq.vec();
  }
  return true;
}

bool RightQuaternionManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
  J.leftCols<3>() = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - so3::Hat(q.vec()));
  J.rightCols<1>() = -2.0 * q.vec();
  return true;
}

}  // namespace seanav::factors
