#include "seanav/factors/imu_factor.h"

#include <Eigen/Cholesky>
#include <stdexcept>
#include <string>
#include <vector>

#include "seanav/factors/so3_manifold.h"
#include "state_blocks.h"

namespace seanav::factors {

namespace {

// Writes the ambient Jacobians of one state's five blocks from the 15x15 tangent Jacobian J
// (columns [dr, dtheta, dv, db_g, db_a]): quaternion block J_theta MinusJacobian(q), which
// satisfies J_ambient PlusJacobian(q) = J_theta since MinusJacobian PlusJacobian = I.
void WriteStateJacobians(const Matrix15d& J, const double* q, double** out) {
  using RowMajor15x3 = Eigen::Matrix<double, 15, 3, Eigen::RowMajor>;
  const int tangent_col[5] = {0, 3, 6, 9, 12};
  for (int k = 0; k < 5; ++k) {
    if (!out[k]) continue;
    if (k == 1) {
      Eigen::Matrix<double, 3, 4, Eigen::RowMajor> M;
      RightQuaternionManifold().MinusJacobian(q, M.data());
      Eigen::Map<Eigen::Matrix<double, 15, 4, Eigen::RowMajor>> Jq(out[k]);
      Jq = J.middleCols<3>(3) * M;
    } else {
      Eigen::Map<RowMajor15x3> Jk(out[k]);
      Jk = J.middleCols<3>(tangent_col[k]);
    }
  }
}

}  // namespace

// Sigma = C C^T (C lower) gives S = C^-1 with S^T S = Sigma^-1: no explicit inverse.
Matrix15d SqrtInformation(const Preintegrator& pim, const char* who) {
  Matrix15d cov = pim.ResidualCovariance();
  if (pim.increments().size() == 1) {
    // One row: its noise moves the velocity by n tau and the position by n tau^2 / 2 (the row's
    // mean force held), perfectly correlated, so the covariance is singular up to rounding (a
    // 1.3 ms interval on the drive log failed the Cholesky). A white noise of density N acting
    // inside the row gives the position var(int_0^tau int_0^s n) = N^2 tau^3 / 3, N^2 tau^3 / 12
    // beyond the held force's N^2 tau^3 / 4, with the same covariance N^2 tau^2 / 2 with the
    // velocity: that difference is added here, where it is needed. Longer intervals are
    // positive definite and keep the model as it is.
    const double tau = NsToSeconds(pim.increments().front().dt);
    const double N = pim.options().accel_noise_density;
    cov.block<3, 3>(imu_residual::kPos, imu_residual::kPos).diagonal().array() +=
        N * N * tau * tau * tau / 12.0;
  }
  const Eigen::LLT<Matrix15d> llt(cov);
  if (pim.increments().empty() || llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        std::string(who) +
        "::Create: residual covariance not positive definite (no increments, or a zero noise or "
        "bias random-walk density)");
  }
  Matrix15d S = llt.matrixL().solve(Matrix15d::Identity());
  S.bottomLeftCorner<6, 9>().setZero();  // exactly zero already; Evaluate relies on it
  return S;
}

// S J, with S lower triangular and block diagonal between [rot, vel, pos] and the biases (the
// covariance is): two triangular products.
Matrix15d Whiten(const Matrix15d& S, const Matrix15d& Jt) {
  Matrix15d W;
  W.topRows<9>().noalias() =
      S.topLeftCorner<9, 9>().triangularView<Eigen::Lower>() * Jt.topRows<9>();
  W.bottomRows<6>().noalias() =
      S.bottomRightCorner<6, 6>().triangularView<Eigen::Lower>() * Jt.bottomRows<6>();
  return W;
}
Eigen::MatrixXd Whiten(const Matrix15d& S, const Eigen::MatrixXd& Jt) {
  Eigen::MatrixXd W(15, Jt.cols());
  W.topRows(9).noalias() = S.topLeftCorner<9, 9>().triangularView<Eigen::Lower>() * Jt.topRows(9);
  W.bottomRows(6).noalias() =
      S.bottomRightCorner<6, 6>().triangularView<Eigen::Lower>() * Jt.bottomRows(6);
  return W;
}

ImuFactor* ImuFactor::Create(const Preintegrator& pim) { return new ImuFactor(pim); }

ImuFactor::ImuFactor(const Preintegrator& pim)
    : pim_(pim), sqrt_info_(SqrtInformation(pim, "ImuFactor")) {}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const ImuState si = internal::StateFromBlocks(parameters),
                 sj = internal::StateFromBlocks(parameters + 5);
  const bool want_jac = jacobians != nullptr;
  ImuResidualJacobians J;
  // First order in the bias from the stored linearization point: smooth in the parameters.
  const Vector15d r = ImuResidual(pim_, pim_.deltas(), si, sj, want_jac ? &J : nullptr);
  Eigen::Map<Vector15d> res(residuals);
  res = sqrt_info_.triangularView<Eigen::Lower>() * r;
  if (want_jac) {
    WriteStateJacobians(Whiten(sqrt_info_, J.J_i), parameters[1], jacobians);
    WriteStateJacobians(Whiten(sqrt_info_, J.J_j), parameters[6], jacobians + 5);
  }
  return true;
}

ImuCalibrationFactor* ImuCalibrationFactor::Create(const Preintegrator& pim) {
  return new ImuCalibrationFactor(pim);
}

ImuCalibrationFactor::ImuCalibrationFactor(const Preintegrator& pim)
    : pim_(pim), sqrt_info_(SqrtInformation(pim, "ImuCalibrationFactor")) {
  if (pim.calibration_size() == 0)
    throw std::invalid_argument(
        "ImuCalibrationFactor::Create: the preintegration has no calibration elements (use "
        "ImuFactor)");
  set_num_residuals(15);
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  *sizes = {3, 4, 3, 3, 3, 3, 4, 3, 3, 3, pim.calibration_size()};
}

bool ImuCalibrationFactor::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const ImuState si = internal::StateFromBlocks(parameters),
                 sj = internal::StateFromBlocks(parameters + 5);
  const int m = pim_.calibration_size();
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(parameters[10], m);
  const bool want_jac = jacobians != nullptr;
  ImuResidualJacobians J;
  Eigen::Matrix<double, 15, Eigen::Dynamic> Jc;
  const Vector15d r = ImuResidual(pim_, pim_.deltas(), si, sj, c, want_jac ? &J : nullptr,
                                  want_jac ? &Jc : nullptr);
  Eigen::Map<Vector15d> res(residuals);
  res = sqrt_info_.triangularView<Eigen::Lower>() * r;
  if (want_jac) {
    WriteStateJacobians(Whiten(sqrt_info_, J.J_i), parameters[1], jacobians);
    WriteStateJacobians(Whiten(sqrt_info_, J.J_j), parameters[6], jacobians + 5);
    if (jacobians[10]) {
      Eigen::Map<Eigen::Matrix<double, 15, Eigen::Dynamic, Eigen::RowMajor>> out(jacobians[10], 15,
                                                                                 m);
      out = Whiten(sqrt_info_, Eigen::MatrixXd(Jc));
    }
  }
  return true;
}

}  // namespace seanav::factors
