// A measurement factor for a chain with the IMU calibration estimated (docs/measurements.md,
// "Calibration states"): the measurement of MeasurementFactor, whose kind may read the IMU's
// rates (a GNSS velocity through the lever arm, a zero-rate update), with those rates corrected
// by core/imu_calibration.h at the state's biases and the calibration estimate.
//
// Parameter blocks: the state's five (MeasurementFactor's), then the calibration elements
// (layout.dim() - 15 of them, the chain's one static block, as ImuCalibrationFactor's).
//
// The models see the 15 navigation and bias elements and read the rates as w_ib_b - (b_g -
// bias_removed), f_b - (b_a - bias_removed): their bias Jacobians are their dependence on the
// rates, H_w = -dr/db_g and H_f = -dr/db_a. Here the rates are the calibrated ones, so the bias
// and calibration columns become H_w dw/dx + H_f df/dx with dw/dx, df/dx the correction's
// Jacobian (ImuCorrectionJacobian), as the filter maps its H (solvers/src/filter/filter.cc).
// The prediction takes the rates of the row that holds the measurement time; the Jacobian takes
// the row before's (independent noise: the same noisy rate in both would correlate the
// Jacobian with the residual, errors in variables).
//
// The lever_arm and time_offset blocks (core/measurement_calibration.h) enter through
// CalibratedInnovation, the filter's function: the lever arm's columns from the kind's own h,
// the time offset's as -H xdot for a measurement on the sensor's clock.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>

#include "seanav/core/imu_calibration.h"
#include "seanav/core/measurement.h"
#include "seanav/core/state_layout.h"
#include "seanav/factors/measurement_factor.h"

namespace seanav::factors {

class CalibratedMeasurementFactor final : public ceres::CostFunction {
 public:
  /// `context`: at the state, with the raw (uncorrected) rate and force of the row holding the
  /// measurement time and a zero bias_removed (MakeContext's default). `w_jac_b`, `f_jac_b`:
  /// the raw rate (rad/s) and force (m/s^2) of the row before, where the rates' Jacobian is
  /// taken. `model` must outlive the factor. on_sensor_clock: the time_offset block applies
  /// (false for aiding rows). `w_mean_b`, `f_mean_b`: the raw rates' mean over the
  /// span about the measurement (other rows than the one in the prediction: Node::w_ib_b_mean),
  /// for the regressors of the time offset and the lever arm (the context's
  /// rates if null). Throws std::invalid_argument as MeasurementFactor does, for a
  /// layout without calibration elements, or for a lever arm or time offset without the
  /// context's earth.
  static CalibratedMeasurementFactor* Create(
      const MeasurementModel* model, const Measurement& m, const MeasurementContext& context,
      const StateLayout& layout, const Eigen::Vector3d& w_jac_b, const Eigen::Vector3d& f_jac_b,
      bool on_sensor_clock = true, const Eigen::Vector3d* w_mean_b = nullptr,
      const Eigen::Vector3d* f_mean_b = nullptr);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const MeasurementFactor& measurement() const { return *inner_; }

  /// The innovation y = z (-) h (unwhitened, the kind's units) at the state s and the
  /// calibration c, as Evaluate's residual sees it (the rates corrected at s's biases and c, the
  /// lever arm and time offset applied), and if H is given the Jacobian in the state's tangent
  /// (dim x 15) at the corrected rates: what a gate against this measurement needs.
  Eigen::VectorXd Innovation(const ImuState& s, const Eigen::VectorXd& c, Eigen::MatrixXd* H) const;

 private:
  CalibratedMeasurementFactor(std::unique_ptr<MeasurementFactor> inner,
                              const MeasurementContext& context, const StateLayout& layout,
                              const Eigen::Vector3d& w_jac_b, const Eigen::Vector3d& f_jac_b,
                              bool on_sensor_clock, const Eigen::Vector3d& w_mean_b,
                              const Eigen::Vector3d& f_mean_b);
  std::unique_ptr<MeasurementFactor> inner_;
  MeasurementContext raw_;
  StateLayout layout_;
  Eigen::Vector3d w_jac_b_, f_jac_b_;
  bool on_sensor_clock_ = true;
  Eigen::Vector3d w_mean_b_, f_mean_b_;   ///< raw mean rates (rad/s, m/s^2)
  bool measurement_calibration_ = false;  ///< lever_arm or time_offset in the layout
};

/// `raw` (a context with raw rates and zero bias_removed) with its rates corrected at the biases
/// b and the calibration c (layout.dim() - 15 elements): w_ib_b and f_b by CorrectImuIncrement,
/// bias_removed = b, so that a model reads exactly the corrected rates at b.
MeasurementContext CalibratedContext(const MeasurementContext& raw, const StateLayout& layout,
                                     const ImuBias& b, const Eigen::VectorXd& c);

}  // namespace seanav::factors
