#include "seanav/factors/prior_factor.h"

#include <Eigen/Cholesky>
#include <stdexcept>

#include "seanav/core/so3.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::factors {

PriorFactor* PriorFactor::Create(const ImuState& prior, const Matrix15d& covariance) {
  const Eigen::LLT<Matrix15d> llt(covariance);
  if (!covariance.isApprox(covariance.transpose(), 1e-12) || llt.info() != Eigen::Success) {
    throw std::invalid_argument("PriorFactor::Create: covariance not symmetric positive definite");
  }
  ImuState p = prior;
  p.q_wb.normalize();
  return new PriorFactor(p, llt.matrixL().solve(Matrix15d::Identity()));
}

bool PriorFactor::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> r(parameters[0]), v(parameters[2]), bg(parameters[3]),
      ba(parameters[4]);
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(parameters[1])).normalized();
  const Eigen::Vector3d dtheta = so3::LogQuat(Eigen::Quaterniond(prior_.q_wb.conjugate() * q));
  Vector15d e;
  e << r - prior_.p_w, dtheta, v - prior_.v_w, bg - prior_.bias.gyro, ba - prior_.bias.accel;
  Eigen::Map<Vector15d> res(residuals);
  res = sqrt_info_ * e;
  if (!jacobians) return true;
  using RowMajor15x3 = Eigen::Matrix<double, 15, 3, Eigen::RowMajor>;
  const int col[5] = {0, 3, 6, 9, 12};
  for (int k = 0; k < 5; ++k) {
    if (!jacobians[k]) continue;
    if (k == 1) {
      // d Log(q0^-1 q Exp(d)) / dd = Jr^-1(dtheta); ambient through MinusJacobian(q).
      Eigen::Matrix<double, 3, 4, Eigen::RowMajor> M;
      RightQuaternionManifold().MinusJacobian(parameters[1], M.data());
      Eigen::Map<Eigen::Matrix<double, 15, 4, Eigen::RowMajor>> Jq(jacobians[k]);
      Jq = sqrt_info_.middleCols<3>(3) * so3::RightJacobianInverse(dtheta) * M;
    } else {
      Eigen::Map<RowMajor15x3> Jk(jacobians[k]);
      Jk = sqrt_info_.middleCols<3>(col[k]);
    }
  }
  return true;
}

}  // namespace seanav::factors
