// IMU samples and increments (docs/conventions.md, "Sensor models").
#pragma once

#include <Eigen/Core>

#include "seanav/core/time.h"

namespace seanav {

/// One IMU row: the MEAN angular rate and specific force over (t - dt, t], body frame FRD.
struct ImuSample {
  TimeNs t = 0;                                   ///< end of the interval (ns)
  Eigen::Vector3d w_b = Eigen::Vector3d::Zero();  ///< angular rate of b w.r.t. i, in b (rad/s)
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();  ///< specific force in b (m/s^2)
};

/// Angle and velocity increments over one interval of length dt: dtheta = w_b dt, dv = f_b dt.
struct ImuIncrement {
  TimeNs dt = 0;                                     ///< interval length (ns), > 0
  Eigen::Vector3d dtheta = Eigen::Vector3d::Zero();  ///< rad
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();      ///< m/s

  /// Increments of a sample covering (t_prev, sample.t].
  static ImuIncrement FromSample(const ImuSample& s, TimeNs t_prev) {
    ImuIncrement inc;
    inc.dt = s.t - t_prev;
    const double dt_s = NsToSeconds(inc.dt);
    inc.dtheta = s.w_b * dt_s;
    inc.dv = s.f_b * dt_s;
    return inc;
  }
  /// The part of this interval that lasts `part` ns (0 < part <= dt), with the rates taken
  /// constant over the interval (the increments scale with the length). Splitting an interval
  /// at a measurement time and integrating both parts meets that time exactly.
  ImuIncrement Part(TimeNs part) const {
    ImuIncrement p;
    p.dt = part;
    const double s = static_cast<double>(part) / static_cast<double>(dt);
    p.dtheta = dtheta * s;
    p.dv = dv * s;
    return p;
  }
};

}  // namespace seanav
