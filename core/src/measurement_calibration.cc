#include "seanav/core/measurement_calibration.h"

#include <stdexcept>
#include <string>

#include "seanav/core/so3.h"

namespace seanav {

bool HasMeasurementCalibration(const StateLayout& layout) {
  return layout.Has("lever_arm") || layout.Has("time_offset");
}

Eigen::Matrix<double, kErrorStateDim, 1> TangentRate(const EarthModel& earth, const ImuState& s,
                                                     const MeasurementContext& c) {
  const Eigen::Matrix3d R_wb = s.q_wb.toRotationMatrix();
  const Eigen::Vector3d w = c.w_ib_b - (s.bias.gyro - c.bias_removed.gyro);
  const Eigen::Vector3d f = c.f_b - (s.bias.accel - c.bias_removed.accel);
  const NominalState n = ToNominalState(earth, s, 0);
  const Eigen::Vector3d g_w = c.C_nw.transpose() * earth.Gravity(n.nav.pos_llh_or_ned);
  Eigen::Matrix<double, kErrorStateDim, 1> r = Eigen::Matrix<double, kErrorStateDim, 1>::Zero();
  r.segment<3>(tangent::kPos) = s.v_w;
  r.segment<3>(tangent::kAtt) = w - R_wb.transpose() * c.w_ie_w;
  r.segment<3>(tangent::kVel) = R_wb * f + g_w - 2.0 * c.w_ie_w.cross(s.v_w);
  return r;
}

Eigen::VectorXd CalibratedInnovation(const MeasurementModel& model, const EarthModel& earth,
                                     const ImuState& s, const MeasurementContext& c,
                                     const Eigen::VectorXd& z, const StateLayout& layout,
                                     const Eigen::VectorXd& calibration, bool on_sensor_clock,
                                     Eigen::MatrixXd* H, const RateMean* rates) {
  const int nc = layout.dim() - kErrorStateDim;
  if (calibration.size() != nc)
    throw std::invalid_argument("CalibratedInnovation: " + std::to_string(calibration.size()) +
                                " calibration elements for a layout with " + std::to_string(nc));
  const bool lever = layout.Has("lever_arm") && model.ReadsLeverArm();
  const bool offset = layout.Has("time_offset") && on_sensor_clock;
  if (!lever && !offset) {
    // Neither block reaches this measurement: the model's own innovation, padded with zeros.
    if (!H) return model.Innovation(s, c, z, nullptr);
    Eigen::MatrixXd H15;
    const Eigen::VectorXd y = model.Innovation(s, c, z, &H15);
    H->setZero(y.size(), layout.dim());
    H->leftCols<kErrorStateDim>() = H15;
    return y;
  }
  Eigen::MatrixXd H18;  // needed for the time offset's column even when H is not asked for
  const Eigen::Vector3d dl =
      lever ? Eigen::Vector3d(calibration.segment<3>(layout.Offset("lever_arm") - kErrorStateDim))
            : Eigen::Vector3d::Zero();
  Eigen::VectorXd y =
      lever ? model.InnovationWithLeverArm(s, c, z, dl, (H || offset) ? &H18 : nullptr)
            : model.Innovation(s, c, z, (H || offset) ? &H18 : nullptr);
  // The context with the mean rates, for the regressors (the file comment).
  MeasurementContext rc = c;
  if (rates) {
    rc.w_ib_b = rates->w_ib_b;
    rc.f_b = rates->f_b;
    rc.bias_removed = rates->bias_removed;
  }
  Eigen::VectorXd col_dt;
  if (offset) {
    const double dt = calibration(layout.Offset("time_offset") - kErrorStateDim);
    const Eigen::VectorXd h_dot = H18.leftCols<kErrorStateDim>() * TangentRate(earth, s, rc);
    y += dt * h_dot;  // z - h(x(t - dt)) = z - h(x(t)) + dt dh/dt
    col_dt = -h_dot;
  }
  if (!H) return y;
  H->setZero(y.size(), layout.dim());
  H->leftCols<kErrorStateDim>() = H18.leftCols<kErrorStateDim>();
  if (lever) {
    // A kind that reads the rates (the antenna's velocity, w x l) has lever arm columns in the
    // rates: taken at the mean ones.
    Eigen::MatrixXd Hm;
    if (rates) model.InnovationWithLeverArm(s, rc, z, dl, &Hm);
    H->middleCols<3>(layout.Offset("lever_arm")) = (rates ? Hm : H18).middleCols<3>(kErrorStateDim);
  }
  if (offset) H->col(layout.Offset("time_offset")) = col_dt;
  return y;
}

}  // namespace seanav
