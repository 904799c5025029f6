#include "seanav/core/imu_calibration.h"

#include <stdexcept>
#include <string>

#include "seanav/core/error_state.h"

namespace seanav {
namespace {

// The off-diagonal elements in the blocks' order: xy, xz, yx, yz, zx, zy (row, then column).
constexpr int kOffRow[6] = {0, 0, 1, 1, 2, 2};
constexpr int kOffCol[6] = {1, 2, 0, 2, 0, 1};

// d(N x) / d(the 6 off-diagonal elements of N): row r has x(c) in the column of element (r, c).
Eigen::Matrix<double, 3, 6> OffDiagonalJacobian(const Eigen::Vector3d& x) {
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  for (int e = 0; e < 6; ++e) J(kOffRow[e], e) = x(kOffCol[e]);
  return J;
}

// M^-1 y for M = I + N.
Eigen::Vector3d SolveMisalignment(const Eigen::Matrix3d& N, const Eigen::Vector3d& y) {
  if (N.isZero(0.0)) return y;
  return (Eigen::Matrix3d::Identity() + N).partialPivLu().solve(y);
}

Eigen::Matrix3d MisalignmentInverse(const Eigen::Matrix3d& N) {
  return (Eigen::Matrix3d::Identity() + N).inverse();
}

}  // namespace

bool HasImuCalibration(const StateLayout& layout) {
  for (const char* b : {"gyro_scale", "accel_scale", "gyro_misalignment", "accel_misalignment",
                        "gyro_g_sensitivity"})
    if (layout.Has(b)) return true;
  return false;
}

ImuCalibration ImuCalibrationFrom(const StateLayout& layout, const Eigen::VectorXd& calibration) {
  if (calibration.size() != layout.dim() - kErrorStateDim)
    throw std::invalid_argument("calibration vector of " + std::to_string(calibration.size()) +
                                " elements for a layout of " +
                                std::to_string(layout.dim() - kErrorStateDim) + " (" +
                                layout.Describe() + ")");
  ImuCalibration c;
  const auto seg = [&](const char* name) {
    return calibration.segment(layout.Offset(name) - kErrorStateDim, layout.Size(name));
  };
  if (layout.Has("gyro_scale")) c.gyro_scale = seg("gyro_scale");
  if (layout.Has("accel_scale")) c.accel_scale = seg("accel_scale");
  for (const char* name : {"gyro_misalignment", "accel_misalignment"}) {
    if (!layout.Has(name)) continue;
    const Eigen::VectorXd n = seg(name);
    Eigen::Matrix3d& N =
        std::string(name) == "gyro_misalignment" ? c.gyro_misalignment : c.accel_misalignment;
    for (int e = 0; e < 6; ++e) N(kOffRow[e], kOffCol[e]) = n(e);
  }
  if (layout.Has("gyro_g_sensitivity")) {
    const Eigen::VectorXd s = seg("gyro_g_sensitivity");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c.gyro_g_sensitivity(i, j) = s(3 * i + j);
  }
  return c;
}

void CorrectImuIncrement(const ImuCalibration& c, const ImuBias& bias, double dt,
                         const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dv,
                         Eigen::Vector3d* dtheta_c, Eigen::Vector3d* dv_c) {
  const Eigen::Vector3d u = dv.cwiseQuotient(Eigen::Vector3d::Ones() + c.accel_scale);
  *dv_c = SolveMisalignment(c.accel_misalignment, u - bias.accel * dt);
  const Eigen::Vector3d r = dtheta.cwiseQuotient(Eigen::Vector3d::Ones() + c.gyro_scale);
  *dtheta_c =
      SolveMisalignment(c.gyro_misalignment, r - bias.gyro * dt - c.gyro_g_sensitivity * *dv_c);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> ImuCorrectionJacobian(
    const StateLayout& layout, const ImuCalibration& c, double dt, const Eigen::Vector3d& dtheta,
    const Eigen::Vector3d& dv, const Eigen::Vector3d& dtheta_c, const Eigen::Vector3d& dv_c) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, layout.dim());
  const Eigen::Matrix3d Ma_inv = MisalignmentInverse(c.accel_misalignment);
  const Eigen::Matrix3d Mg_inv = MisalignmentInverse(c.gyro_misalignment);
  const Eigen::Vector3d Da_inv = (Eigen::Vector3d::Ones() + c.accel_scale).cwiseInverse();
  const Eigen::Vector3d Dg_inv = (Eigen::Vector3d::Ones() + c.gyro_scale).cwiseInverse();
  const Eigen::Vector3d u = dv.cwiseProduct(Da_inv), r = dtheta.cwiseProduct(Dg_inv);
  // Rows 3-5, d(dv), from the accelerometer's terms; each also reaches rows 0-2 through S_g:
  // d(dtheta) += -M_g^-1 S_g d(dv).
  const Eigen::Matrix3d gyro_from_dv = -Mg_inv * c.gyro_g_sensitivity;
  const auto accel_columns = [&](int col, const Eigen::Matrix<double, 3, Eigen::Dynamic>& A) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic> ddv = -Ma_inv * A;
    J.block(3, col, 3, A.cols()) = ddv;
    J.block(0, col, 3, A.cols()) = gyro_from_dv * ddv;
  };
  accel_columns(kBa, Eigen::Matrix3d::Identity() * dt);
  if (layout.Has("accel_scale"))
    accel_columns(layout.Offset("accel_scale"),
                  Eigen::Matrix3d(Da_inv.cwiseProduct(u).asDiagonal()));
  if (layout.Has("accel_misalignment"))
    accel_columns(layout.Offset("accel_misalignment"), OffDiagonalJacobian(dv_c));
  // Rows 0-2 from the gyro's own terms.
  J.block<3, 3>(0, kBg) = -Mg_inv * dt;
  if (layout.Has("gyro_scale"))
    J.block<3, 3>(0, layout.Offset("gyro_scale")) =
        -Mg_inv * Eigen::Matrix3d(Dg_inv.cwiseProduct(r).asDiagonal());
  if (layout.Has("gyro_misalignment"))
    J.block<3, 6>(0, layout.Offset("gyro_misalignment")) = -Mg_inv * OffDiagonalJacobian(dtheta_c);
  if (layout.Has("gyro_g_sensitivity")) {
    Eigen::Matrix<double, 3, 9> Js = Eigen::Matrix<double, 3, 9>::Zero();
    for (int i = 0; i < 3; ++i) Js.block<1, 3>(i, 3 * i) = dv_c.transpose();
    J.block<3, 9>(0, layout.Offset("gyro_g_sensitivity")) = -Mg_inv * Js;
  }
  return J;
}

}  // namespace seanav
