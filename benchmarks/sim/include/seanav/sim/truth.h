// The true motion of the IMU along a voyage, evaluable at any time, and what a perfect IMU and
// a perfect GNSS antenna would measure (docs/voyages.md).
//
// Velocity, attitude and angular rate are analytic (from the Voyage); the position is the
// integral of the velocity: latitude, longitude and height obey
//   lat' = v_N / (R_N + h),  lon' = v_E / ((R_E + h) cos lat),  h' = -v_D
// (flat Earth: NED metres, p' = v_n), integrated by classical RK4 on a fixed grid of 10 ms
// aligned to the start, with one partial RK4 step from the grid point below the asked time. The
// RK4 error over a voyage is below 1e-9 m (the velocity is smooth; see the truth tests), and the
// value at a time depends only on that time, not on the order of queries.
//
// Optional wave-induced motion (sim/waves.h) moves the vessel's rotation centre off the smooth
// track (surge, sway, heave) and turns it (roll, pitch, yaw offsets); the IMU sits at
// imu_offset_b from the rotation centre, so it also feels the lever-arm accelerations. The wave
// phases follow the track's displacement along the wave direction, integrated with the position.
// The offsets are added analytically (position = track (+) offsets), so their rates and
// accelerations are exact; terms of order |offset| v / R (1e-6 m/s) are left out.
//
// The IMU senses (Groves 2013, Eqs. 5.46, 5.54):
//   w_ib_b = C_bn (w_ie_n + w_en_n) + w_nb_b
//   f_b    = C_bn (dv_n/dt + (2 w_ie_n + w_en_n) x v_n - g_n)
// and a data-set row holds their MEAN over (t - dt, t], computed by 2-point Gauss-Legendre
// quadrature on the parts of the interval between the voyage's kinks (Voyage::boundaries): at
// 100 Hz within 1e-11 rad/s and 4e-9 m/s^2 of a much finer rule in sea state 4 (truth_test).
// For those nodes the offsets from the track are added to first order and the wave phases are
// rotated from the interval's middle; At() and AtSeconds() evaluate everything exactly.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "seanav/core/earth_model.h"
#include "seanav/core/imu.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/time.h"
#include "seanav/sim/voyage.h"
#include "seanav/sim/waves.h"

namespace seanav::sim {

/// The true state of the IMU and its instantaneous sensed quantities.
struct TruthState {
  TimeNs t = 0;  ///< ns (for At(double) the nearest ns)
  /// Position in the Earth model's coordinates (lat rad, lon rad, h m; flat: NED m), as
  /// NavState::pos_llh_or_ned.
  Eigen::Vector3d pos_llh_or_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();  ///< d(v_n)/dt, NED components (m/s^2)
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();  ///< rate of b w.r.t. n, in b (rad/s)
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();  ///< what a perfect gyro senses (rad/s)
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();  ///< what a perfect accelerometer senses (m/s^2)

  NavState nav() const {
    NavState s;
    s.t = t;
    s.pos_llh_or_ned = pos_llh_or_ned;
    s.v_n = v_n;
    s.q_nb = q_nb;
    return s;
  }
};

class Truth {
 public:
  /// The voyage starts at time t0 (ns) at position start_pos (EarthModel convention). waves:
  /// optional wave motion (null = calm); imu_offset_b: the IMU from the rotation centre (m, in b).
  Truth(Voyage voyage, const EarthModelOptions& earth, const Eigen::Vector3d& start_pos, TimeNs t0,
        std::shared_ptr<const WaveMotion> waves = nullptr,
        const Eigen::Vector3d& imu_offset_b = Eigen::Vector3d::Zero());

  TimeNs t0() const { return t0_; }
  TimeNs t_end() const { return t0_ + SecondsToNs(voyage_.duration()); }
  const Voyage& voyage() const { return voyage_; }
  const EarthModel& earth() const { return earth_; }

  TruthState At(TimeNs t) const { return AtSeconds(NsToSeconds(t - t0_)); }
  /// At s seconds after t0 (any real time, for quadrature).
  TruthState AtSeconds(double s) const;

  /// A perfect IMU's row for the interval (t_begin, t_end]: mean rate and specific force.
  ImuSample MeanImu(TimeNs t_begin, TimeNs t_end) const;

  /// Antenna position (EarthModel convention) for a lever arm l_b (m, in b): pos (+) C_nb l_b.
  Eigen::Vector3d AntennaPosition(const TruthState& s, const Eigen::Vector3d& l_b) const;
  /// Antenna velocity w.r.t. the Earth (m/s): v_n + C_nb (w_eb_b x l_b), with
  /// w_eb_b = w_nb_b + C_bn w_en_n, expressed in the n-frame AT THE ANTENNA (as a receiver
  /// reports it; it differs from the IMU's n by the angle |l| / R).
  Eigen::Vector3d AntennaVelocity(const TruthState& s, const Eigen::Vector3d& l_b) const;

 private:
  // The integrated state: the track's position (3) and its displacement along the wave
  // direction (m).
  using State = Eigen::Vector4d;
  State PosDot(const State& x, double s) const;
  State Rk4(const State& x, double s, double h) const;
  State Position(double s) const;
  /// exact_position false: the offsets from the track added to first order (for the IMU).
  TruthState AtSeconds(double s, const State& track, const WavePhases* anchor,
                       bool exact_position) const;
  Eigen::Vector3d Displace(const Eigen::Vector3d& pos, const Eigen::Vector3d& dp_n,
                           bool exact) const;
  Eigen::Vector3d VelocityN(double s) const;

  Voyage voyage_;
  EarthModel earth_;
  Eigen::Vector3d start_pos_;
  TimeNs t0_;
  std::shared_ptr<const WaveMotion> waves_;
  Eigen::Vector3d imu_offset_b_;
  double wave_dir_cos_ = 1.0, wave_dir_sin_ = 0.0;
  // Position on the grid: knots every kKnotSteps grid steps, and a cursor (mutable cache).
  static constexpr double kGridStep = 0.01;  ///< s
  static constexpr long kKnotSteps = 100;
  mutable std::vector<State> knots_;  ///< state at grid index k * kKnotSteps
  mutable long cursor_index_ = 0;
  mutable State cursor_pos_;
  mutable WaveCoefficients wave_coefficients_;  ///< reused while the track's rates stay the same
  mutable WavePhases wave_anchor_;              ///< MeanImu's phases at an interval's middle
};

}  // namespace seanav::sim
