// The factor of any measurement kind (core/measurement.h, docs/measurements.md): one measurement
// z with covariance R against one smoother state. The model's Innovation gives y = z (-) h(x)
// and H = dh/dd with respect to the state's tangent (seanav::Dual through the kind's one
// templated h); this adapter only whitens and maps the Jacobian onto Ceres' blocks, so a new
// kind needs no factor code of its own.
//
// Parameter blocks, as the ImuFactor's state: p_w (3, m), q_wb (4, Eigen order x y z w,
// RightQuaternionManifold), v_w (3, m/s), b_g (3, rad/s), b_a (3, m/s^2); a kind that does not
// read a block gets a zero Jacobian for it.
//
// Residual (dim): r = -L^-1 y = L^-1 (h (-) z), R = L L^T: prediction minus measurement,
// whitened (the negative of the filter's whitened innovation). Jacobians: dr/dd = L^-1 H on the
// tangent; the ambient Jacobian of q_wb is that times the manifold's MinusJacobian, so Ceres'
// product with PlusJacobian gives the tangent one back exactly.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>

#include "seanav/core/measurement.h"

namespace seanav::factors {

class MeasurementFactor final : public ceres::CostFunction {
 public:
  /// `model` must outlive the factor (the estimator keeps its models); the context is copied
  /// (its earth pointer, if set, must outlive the factor too). Throws std::invalid_argument if
  /// z or R do not fit the kind, or R is not positive definite.
  static MeasurementFactor* Create(const MeasurementModel* model, const Measurement& m,
                                   const MeasurementContext& context);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  /// Evaluate with another context (the same kind, measurement and whitening): a wrapper that
  /// corrects the context's rates per evaluation (CalibratedMeasurementFactor).
  bool EvaluateAt(const MeasurementContext& context, double const* const* parameters,
                  double* residuals, double** jacobians) const;

  const MeasurementModel& model() const { return *model_; }
  /// L^-1 with R = L L^T (lower triangular).
  const Eigen::MatrixXd& sqrt_information() const { return W_; }
  const Eigen::VectorXd& z() const { return z_; }

  /// Writes a residual's Jacobian on the tangent, J (rows x 15, tangent order), into the five
  /// state blocks' ambient Jacobians (row-major; a null entry is skipped), q_wb's through the
  /// manifold's MinusJacobian at p[1].
  static void WriteStateJacobians(const Eigen::MatrixXd& J, double const* const* p,
                                  double** jacobians);

 private:
  MeasurementFactor(const MeasurementModel* model, const Measurement& m,
                    const MeasurementContext& context, const Eigen::MatrixXd& W);
  const MeasurementModel* model_;
  Eigen::VectorXd z_;
  MeasurementContext context_;
  Eigen::MatrixXd W_;
};

}  // namespace seanav::factors
