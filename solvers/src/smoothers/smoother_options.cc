// SmootherOptions: validation and the option table (seanav-run --set, --list).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "seanav/solvers/smoother.h"

namespace seanav {

std::string SmootherOptions::Validate() const {
  if (const std::string e = ValidateCommon(); !e.empty()) return e;
  if (!calibration.empty()) {
    if (!CalibrationProcess{calibration_tau}.IsConstant())
      return "calibration_tau: the smoothers' calibration blocks are random constants over the "
             "voyage; leave calibration_tau at inf";
  }
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(window)) return "window must be finite and > 0 s";
  if (!positive(loss_scale)) return "loss_scale must be finite and > 0";
  if (window_iterations < 1 || batch_iterations < 1) return "iterations must be >= 1";
  if (!(function_tolerance > 0.0 && function_tolerance < 1.0))
    return "function_tolerance must be in (0, 1)";
  if (!(relinearize_gyro_bias > 0.0) || !(relinearize_accel_bias > 0.0) ||
      !(relinearize_calibration > 0.0))
    return "relinearize thresholds must be > 0";
  return {};
}

void BindSmootherOptions(SmootherOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  BindCommonOptions(o, t);
  t->Number("window", &o->window, "s",
            "fixed lag: a state leaves the window when the newest is more than this after it", 0.0,
            inf, true);
  t->Custom(
      {"loss", "none|huber|cauchy", "", "", "robust loss on the measurement factors", ""},
      [o](const std::string& v) {
        if (v == "none") {
          o->loss = SmootherOptions::Loss::kNone;
        } else if (v == "huber") {
          o->loss = SmootherOptions::Loss::kHuber;
        } else if (v == "cauchy") {
          o->loss = SmootherOptions::Loss::kCauchy;
        } else {
          throw std::invalid_argument("option 'loss': expected one of none|huber|cauchy, got '" +
                                      v + "'");
        }
      },
      [o] {
        switch (o->loss) {
          case SmootherOptions::Loss::kHuber:
            return std::string("huber");
          case SmootherOptions::Loss::kCauchy:
            return std::string("cauchy");
          case SmootherOptions::Loss::kNone:
            break;
        }
        return std::string("none");
      });
  t->Number("loss_scale", &o->loss_scale, "sigma",
            "the loss's scale, in whitened residual units (Huber: quadratic up to this norm)", 0.0,
            inf, true);
  t->Integer("window_iterations", &o->window_iterations,
             "window: solver iterations per epoch (warm started)", 1, 1000);
  t->Integer("batch_iterations", &o->batch_iterations, "batch: solver iterations", 1, 100000);
  t->Number("function_tolerance", &o->function_tolerance, "",
            "a solve stops when an iteration changes the cost by less than this fraction", 0.0, 1.0,
            true, true);
  t->Custom(
      {"window_linear_solver", "sparse_normal_cholesky|dense_normal_cholesky|dense_qr", "", "",
       "window: Ceres' linear solver", ""},
      [o](const std::string& v) {
        using L = SmootherOptions::LinearSolver;
        if (v == "sparse_normal_cholesky") {
          o->window_linear_solver = L::kSparseNormalCholesky;
        } else if (v == "dense_normal_cholesky") {
          o->window_linear_solver = L::kDenseNormalCholesky;
        } else if (v == "dense_qr") {
          o->window_linear_solver = L::kDenseQr;
        } else {
          throw std::invalid_argument(
              "option 'window_linear_solver': expected one of "
              "sparse_normal_cholesky|dense_normal_cholesky|dense_qr, got '" +
              v + "'");
        }
      },
      [o] {
        switch (o->window_linear_solver) {
          case SmootherOptions::LinearSolver::kDenseNormalCholesky:
            return std::string("dense_normal_cholesky");
          case SmootherOptions::LinearSolver::kDenseQr:
            return std::string("dense_qr");
          case SmootherOptions::LinearSolver::kSparseNormalCholesky:
            break;
        }
        return std::string("sparse_normal_cholesky");
      });
  t->Number("relinearize_gyro_bias", &o->relinearize_gyro_bias, "rad/s",
            "re-integrate an IMU factor when its first state's gyro bias moved more than this", 0.0,
            inf, true);
  t->Number("relinearize_accel_bias", &o->relinearize_accel_bias, "m/s^2",
            "re-integrate an IMU factor when its first state's accel bias moved more than this",
            0.0, inf, true);
  t->Number("relinearize_calibration", &o->relinearize_calibration, "prior sigma",
            "batch, window: re-integrate an IMU factor when a calibration element moved more than "
            "this fraction of its prior sigma",
            0.0, inf, true);
  t->Bool("imu_bias_at_initial", &o->imu_bias_at_initial,
          "integrate every IMU factor at the initial bias estimate (else at its state's estimate)");
  t->Bool("earth_rotation", &o->earth_rotation,
          "Earth rotation in the IMU preintegration (false: ECEF taken as inertial, gravity with "
          "its centrifugal part)");
  t->Bool("first_estimate_jacobians", &o->first_estimate_jacobians,
          "window: the oldest state's factors keep their Jacobians at the prior's linearization "
          "point");
  t->Bool("dense_output", &o->dense_output, "also output the state at every IMU row");
}

}  // namespace seanav
