// The measurement side of the calibration blocks (docs/conventions.md, "Calibration blocks"):
// the GNSS antenna's lever arm and the IMU-GNSS time offset, one function for the filter and the
// factors alike.
//
// lever_arm (m, in b): a correction dl_b added to the lever arm a kind's series already uses
// (the data set's gnss.lever_arm_m, or zero with use_lever_arm=false). Only kinds that read the
// antenna's lever arm see it (MeasurementModel::ReadsLeverArm); its columns are autodiffed
// through the kind's own h.
//
// time_offset (s): dt added to the IMU's stamps to put them on the sensor's clock, beyond what
// the data set already applied. A measurement stamped t on the sensor's clock is then valid at
// t - dt on the state's (the IMU's) timeline, so to first order in dt
//
//   h(x(t - dt)) = h(x(t)) - dt H xdot,      H = dh/dd at x(t), xdot the state's tangent rate
//
// with xdot = [v_w; w_eb_b; a_w; 0; 0] (TangentRate): the column of dt is -H xdot and the
// innovation at the estimate dt_est is y(x) + dt_est H xdot. The second-order term, dt^2/2
// times h's second derivative along the motion (0.5 a dt^2 for a position: 1.5 cm at 3 m/s^2
// and 0.1 s), and the change of the rates inside xdot are left out. Only measurements on the
// sensor's clock take it (the data set's own series and GNSS fixes); aiding rows (the
// platform's motion, stated on the IMU's timeline: zero velocity, non-holonomic) do not.
//
// xdot reads the IMU's rates: one
// row's carry its noise into the column (a consumer MEMS: 0.04 m/s^2 per 100 Hz row against a
// vessel's 0.1 m/s^2 RMS), and noise in a regressor biases its coefficient towards zero (errors
// in variables: a 0.1 s offset on a simulated harbour voyage came out as 0.04 s). So the
// estimators pass mean rates (RateMean) of rows other than the one whose rates are in the
// prediction, so that their noise is independent of the residual's: the filter over the
// kFilterRateSpan before it (causal), the smoothers over the kSmootherRateSpan centred on the
// measurement (no lag).
//
// The same holds for the lever arm's columns of a kind that reads the rates: the antenna's
// velocity v + R (w x l) has dh/dl = R [w]x, and one row's gyro noise in it (consumer: 3e-3
// rad/s per row) is taken for rotation that shows the lever arm: on a level harbour voyage,
// where nothing shows the vertical lever arm (navigation grade: posterior sigma 0.2985 m of a
// 0.3 m prior), consumer grade "learnt" it to 0.247 m and put it 1.06 m off with the row's
// rates, the noise shared by prediction and Jacobian pulling the arm towards zero. So those
// columns are taken at the mean rates too (as the IMU terms' columns are at the row before:
// docs/estimators.md); the prediction keeps the row's.
#pragma once

#include <Eigen/Core>

#include "seanav/core/earth_model.h"
#include "seanav/core/error_state.h"
#include "seanav/core/measurement.h"
#include "seanav/core/state.h"
#include "seanav/core/state_layout.h"

namespace seanav {

/// Whether a layout names lever_arm or time_offset.
bool HasMeasurementCalibration(const StateLayout& layout);

/// s: the filter's regressors average the IMU's rates over this span of rows before the last
/// (causal: 10 rows at 100 Hz, a third of a row's white noise, 0.05 s of lag).
inline constexpr double kFilterRateSpan = 0.1;
/// s: the smoothers' regressors average them over this span centred on the measurement (no
/// lag; the row in the prediction left out). A car's or a vessel's vibration is not white
/// noise to a 0.1 s mean: on the drive log, the time offset from the velocities alone followed
/// a known 25.6 ms shift of the IMU's stamps by 7.6 ms with the 0.1 s causal mean (eskf), by
/// 22.2 ms with a 0.5 s centred mean and by 21.1 ms with 1 s (batch), and came to +18.4 and
/// 0.0 ms on the log as shipped with those two; the positions, which need no acceleration,
/// followed the shift by 26.4 ms and gave -1.6 ms.
inline constexpr double kSmootherRateSpan = 1.0;

/// Mean IMU rates for TangentRate, with the bias removed from them as in MeasurementContext.
struct RateMean {
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();  ///< rad/s
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();     ///< m/s^2
  ImuBias bias_removed;
};

/// The tangent rate of the state s (docs/conventions.md, smoother tangent) with the context's
/// rates at s's biases (w = w_ib_b - (b_g - bias_removed), f likewise): dp_w/dt = v_w, the
/// attitude's right tangent turns at w_eb_b = w - R_wb^T w_ie_w, dv_w/dt = R_wb f + g_w -
/// 2 w_ie_w x v_w (g_w: normal gravity, with the centrifugal term, rotated into w by C_nw^T),
/// biases 0.
Eigen::Matrix<double, kErrorStateDim, 1> TangentRate(const EarthModel& earth, const ImuState& s,
                                                     const MeasurementContext& c);

/// The innovation y of measurement z at state s and the calibration estimate `calibration`
/// (layout.dim() - 15 elements, layout order), with its lever_arm and time_offset blocks applied
/// as the file comment says (time_offset only if on_sensor_clock), and if H is given its
/// Jacobian dh/d[d; c], dim x layout.dim(): the tangent's 15 columns, then the lever arm's and
/// the time offset's; the IMU blocks' columns are zero (their dependence goes through the
/// context's rates, which the caller maps: filter.cc, CalibratedMeasurementFactor). The time
/// offset's state rate and the lever arm's columns read `rates` if given, else the context's. The
/// lever arm's columns leave out dt_est d(H xdot)/dl (dt_est |w| of a column: 2% at 0.1 s and 0.2
/// rad/s). With neither block in the layout it is the model's Innovation, bit for bit.
Eigen::VectorXd CalibratedInnovation(const MeasurementModel& model, const EarthModel& earth,
                                     const ImuState& s, const MeasurementContext& c,
                                     const Eigen::VectorXd& z, const StateLayout& layout,
                                     const Eigen::VectorXd& calibration, bool on_sensor_clock,
                                     Eigen::MatrixXd* H, const RateMean* rates = nullptr);

}  // namespace seanav
