#include "seanav/factors/calibrated_measurement_factor.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "seanav/core/measurement_calibration.h"
#include "state_blocks.h"

namespace seanav::factors {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

MeasurementContext Corrected(const MeasurementContext& raw, const ImuCalibration& cal,
                             const ImuBias& b) {
  MeasurementContext ctx = raw;
  // Rates as one second's increments: the correction is linear in dt.
  CorrectImuIncrement(cal, b, 1.0, raw.w_ib_b, raw.f_b, &ctx.w_ib_b, &ctx.f_b);
  ctx.bias_removed = b;
  return ctx;
}

}  // namespace

MeasurementContext CalibratedContext(const MeasurementContext& raw, const StateLayout& layout,
                                     const ImuBias& b, const Eigen::VectorXd& c) {
  return Corrected(raw, ImuCalibrationFrom(layout, c), b);
}

CalibratedMeasurementFactor* CalibratedMeasurementFactor::Create(
    const MeasurementModel* model, const Measurement& m, const MeasurementContext& context,
    const StateLayout& layout, const Eigen::Vector3d& w_jac_b, const Eigen::Vector3d& f_jac_b,
    bool on_sensor_clock, const Eigen::Vector3d* w_mean_b, const Eigen::Vector3d* f_mean_b) {
  if (layout.dim() <= kErrorStateDim)
    throw std::invalid_argument("CalibratedMeasurementFactor: the layout has no calibration");
  if (HasMeasurementCalibration(layout) && !context.earth)
    throw std::invalid_argument(
        "CalibratedMeasurementFactor: a lever arm or time offset needs the context's earth");
  std::unique_ptr<MeasurementFactor> inner(MeasurementFactor::Create(model, m, context));
  return new CalibratedMeasurementFactor(std::move(inner), context, layout, w_jac_b, f_jac_b,
                                         on_sensor_clock, w_mean_b ? *w_mean_b : context.w_ib_b,
                                         f_mean_b ? *f_mean_b : context.f_b);
}

CalibratedMeasurementFactor::CalibratedMeasurementFactor(
    std::unique_ptr<MeasurementFactor> inner, const MeasurementContext& context,
    const StateLayout& layout, const Eigen::Vector3d& w_jac_b, const Eigen::Vector3d& f_jac_b,
    bool on_sensor_clock, const Eigen::Vector3d& w_mean_b, const Eigen::Vector3d& f_mean_b)
    : inner_(std::move(inner)),
      raw_(context),
      layout_(layout),
      w_jac_b_(w_jac_b),
      f_jac_b_(f_jac_b),
      on_sensor_clock_(on_sensor_clock),
      w_mean_b_(w_mean_b),
      f_mean_b_(f_mean_b),
      measurement_calibration_(HasMeasurementCalibration(layout)) {
  set_num_residuals(inner_->num_residuals());
  *mutable_parameter_block_sizes() = {3, 4, 3, 3, 3, layout_.dim() - kErrorStateDim};
}

bool CalibratedMeasurementFactor::Evaluate(double const* const* p, double* residuals,
                                           double** jacobians) const {
  const int nc = layout_.dim() - kErrorStateDim;
  ImuBias b;
  b.gyro = Eigen::Map<const Eigen::Vector3d>(p[3]);
  b.accel = Eigen::Map<const Eigen::Vector3d>(p[4]);
  const Eigen::Map<const Eigen::VectorXd> c(p[5], nc);
  const ImuCalibration cal = ImuCalibrationFrom(layout_, c);
  const MeasurementContext ctx = Corrected(raw_, cal, b);
  const int n = num_residuals();
  RowMajor J_bg(n, 3), J_ba(n, 3);
  Eigen::MatrixXd J_meas;  // n x nc: the lever arm's and the time offset's columns
  if (measurement_calibration_) {
    // The innovation with the lever arm and time offset applied, its tangent columns written as
    // MeasurementFactor writes its own.
    const ImuState s = internal::StateFromBlocks(p);
    RateMean mean;  // the raw mean rates corrected as the context's
    CorrectImuIncrement(cal, b, 1.0, w_mean_b_, f_mean_b_, &mean.w_ib_b, &mean.f_b);
    mean.bias_removed = b;
    Eigen::MatrixXd H;
    const Eigen::VectorXd y =
        CalibratedInnovation(inner_->model(), *ctx.earth, s, ctx, inner_->z(), layout_, c,
                             on_sensor_clock_, jacobians ? &H : nullptr, &mean);
    const Eigen::MatrixXd& W = inner_->sqrt_information();
    Eigen::Map<Eigen::VectorXd>(residuals, n) = -(W * y);
    if (!jacobians) return true;
    const Eigen::MatrixXd J = W * H;
    double* state_jac[5] = {jacobians[0], jacobians[1], jacobians[2], J_bg.data(), J_ba.data()};
    MeasurementFactor::WriteStateJacobians(J.leftCols<kErrorStateDim>(), p, state_jac);
    J_meas = J.rightCols(nc);
  } else {
    if (!jacobians) return inner_->EvaluateAt(ctx, p, residuals, nullptr);
    double* inner_jac[5] = {jacobians[0], jacobians[1], jacobians[2], J_bg.data(), J_ba.data()};
    if (!inner_->EvaluateAt(ctx, p, residuals, inner_jac)) return false;
  }
  // d[w; f]/d[b_g, b_a, c] at the row before (its raw rates corrected at this b and c).
  Eigen::Vector3d w_c, f_c;
  CorrectImuIncrement(cal, b, 1.0, w_jac_b_, f_jac_b_, &w_c, &f_c);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> D =
      ImuCorrectionJacobian(layout_, cal, 1.0, w_jac_b_, f_jac_b_, w_c, f_c)
          .rightCols(layout_.dim() - kBg);  // the layout's order: b_g, b_a, c
  RowMajor J = -J_bg * D.topRows<3>() - J_ba * D.bottomRows<3>();  // n x (6 + nc)
  if (measurement_calibration_) J.rightCols(nc) += J_meas;
  if (jacobians[3]) Eigen::Map<RowMajor>(jacobians[3], n, 3) = J.leftCols<3>();
  if (jacobians[4]) Eigen::Map<RowMajor>(jacobians[4], n, 3) = J.middleCols<3>(3);
  if (jacobians[5]) Eigen::Map<RowMajor>(jacobians[5], n, nc) = J.rightCols(nc);
  return true;
}

Eigen::VectorXd CalibratedMeasurementFactor::Innovation(const ImuState& s, const Eigen::VectorXd& c,
                                                        Eigen::MatrixXd* H) const {
  const int nc = layout_.dim() - kErrorStateDim;
  if (c.size() != nc)
    throw std::invalid_argument(
        "CalibratedMeasurementFactor::Innovation: " + std::to_string(c.size()) +
        " calibration elements for " + std::to_string(nc));
  const ImuCalibration cal = ImuCalibrationFrom(layout_, c);
  const MeasurementContext ctx = Corrected(raw_, cal, s.bias);
  if (!measurement_calibration_) return inner_->model().Innovation(s, ctx, inner_->z(), H);
  RateMean mean;
  CorrectImuIncrement(cal, s.bias, 1.0, w_mean_b_, f_mean_b_, &mean.w_ib_b, &mean.f_b);
  mean.bias_removed = s.bias;
  Eigen::MatrixXd H_all;
  const Eigen::VectorXd y =
      CalibratedInnovation(inner_->model(), *ctx.earth, s, ctx, inner_->z(), layout_, c,
                           on_sensor_clock_, H ? &H_all : nullptr, &mean);
  if (H) *H = H_all.leftCols<kErrorStateDim>();
  return y;
}

}  // namespace seanav::factors
