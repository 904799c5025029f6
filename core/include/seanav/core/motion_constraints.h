// Measurements the platform's motion makes, not a sensor (docs/measurements.md, "Stationary
// updates" and "Non-holonomic constraint"): one templated h(x) each, registered as built-in kinds
// in core/measurement.cc and used by every estimator through the generic path (the filter's
// update, factors::MeasurementFactor). solvers/aiding.h makes their rows from a data set.
//
//  - `zero_velocity` (ZUPT): at rest the IMU's velocity w.r.t. the Earth is zero. z = 0 (3, m/s,
//    NED); h = C_nw v_w.
//  - `zero_angular_rate` (ZARU): at rest the body turns with the Earth only, so the gyros read
//    their bias plus the Earth rate. z = the mean gyro reading over a rest window (rad/s, b);
//    h = b_g + R_wb^T w_ie_w. It measures all three gyro biases, the vertical one included, which
//    nothing else does at rest.
//  - `nonholonomic` (NHC): a wheeled land vehicle does not slip sideways nor leave the road, so
//    the velocity of a point on it (the rear axle's centre, say, at point_m from the IMU in b)
//    has no lateral or vertical component in b. z = 0 (2, m/s: y, z in b); h = the y and z of
//    v_b = R_wb^T v_w + w_eb_b x l, with w_eb_b from the context's gyro rate as the GNSS
//    velocity's. Refused for a vessel, which drifts and heaves (solvers/aiding.h).
#pragma once

#include <Eigen/Core>

#include "seanav/core/measurement.h"

namespace seanav {

struct ZeroVelocityFunctor : MeasurementFunctor<3> {
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    return c.C_nw.cast<T>() * x.v_w;
  }
};

struct ZeroAngularRateFunctor : MeasurementFunctor<3> {
  template <typename T>
  Eigen::Matrix<T, 3, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    return x.b_g + x.R_wb.transpose() * c.w_ie_w.cast<T>();
  }
};

struct NonholonomicFunctor : MeasurementFunctor<2> {
  Eigen::Vector3d l_b = Eigen::Vector3d::Zero();  ///< the constrained point from the IMU, b (m)
  template <typename T>
  Eigen::Matrix<T, 2, 1> Predict(const StateView<T>& x, const MeasurementContext& c) const {
    const Eigen::Matrix<T, 3, 1> w_eb_b =
        (c.w_ib_b.cast<T>() - (x.b_g - c.bias_removed.gyro.cast<T>())) -
        x.R_wb.transpose() * c.w_ie_w.cast<T>();
    const Eigen::Matrix<T, 3, 1> v_b = x.R_wb.transpose() * x.v_w + w_eb_b.cross(l_b.cast<T>());
    return v_b.template tail<2>();
  }
};

}  // namespace seanav
