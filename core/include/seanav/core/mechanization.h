// Strapdown INS mechanization in the local-level n-frame (NED), from angle and velocity
// increments. The propagation step of every filter and the paper's "INS".
//
// One step over an interval of length T, from state k-1 (position, v_n, C_nb) with increments
// alpha = int w_b dt and dv = int f_b dt (derivations in docs/mechanization.md):
//   attitude   C_nb(k) = Exp(-zeta) C_nb(k-1) Exp(alpha + beta)
//              zeta = (w_ie_n + w_en_n) T at mid-interval, beta = two-sample coning correction
//   velocity   v(k) = v(k-1) + Exp(-zeta/2) C_nb(k-1) [Jl(alpha) dv + sculling]
//                     + (g_n - (2 w_ie_n + w_en_n) x v_n) T   (slow terms at mid-interval)
//   position   dp_n = v(k-1) T + Exp(-zeta/2) C_nb(k-1) T Gamma2(alpha) dv
//                     + 1/2 (g_n - coriolis) T^2, then latitude, longitude, height with the
//                     radii of curvature at mid-interval (flat Earth: NED metres directly).
// Jl(alpha) dv and T Gamma2(alpha) dv are the exact velocity and position increments, in the
// start-of-interval body frame, of a constant rate and specific force over the interval; the
// coning and sculling terms add the effect of a linearly varying rate (Savage 1998, J. Guidance
// Control Dyn. 21(1) Eqs. 7-8 and 21(2); generalized here to unequal consecutive intervals so a
// step split at a measurement time stays consistent).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "seanav/core/earth_model.h"
#include "seanav/core/imu.h"
#include "seanav/core/state.h"
#include "seanav/core/time.h"

namespace seanav {

enum class VerticalChannel {
  kFree,  ///< integrate height and down velocity (unstable: errors grow with e-folding sqrt(R/2g))
  kHold,  ///< hold height at its value when the hold began and the down velocity at 0 (a ship at
          ///< sea level)
};

struct MechanizationOptions {
  EarthModelOptions earth;                            ///< full WGS-84 (default) or flat Earth
  VerticalChannel vertical = VerticalChannel::kFree;  ///< see VerticalChannel
  bool coning_correction = true;    ///< two-sample coning term (off only for studies and tests)
  bool sculling_correction = true;  ///< two-sample sculling term (off only for studies and tests)
  /// Largest accepted interval (ns); longer gaps are rejected by Step (default 1 s).
  TimeNs max_interval = kNsPerSecond;

  std::string Validate() const;  ///< empty if valid
};

class Strapdown {
 public:
  /// Throws std::invalid_argument if the options are invalid.
  Strapdown(const MechanizationOptions& options, const NavState& initial);

  /// Integrates one interval (t, t + inc.dt] of bias-corrected increments. Throws
  /// std::invalid_argument for dt <= 0 or dt > max_interval.
  void Step(const ImuIncrement& inc);

  const NavState& state() const { return state_; }
  /// Replaces the state (a filter's correction). The increment history used by the coning and
  /// sculling terms is kept: the motion did not change, only its estimate. The held height
  /// (VerticalChannel::kHold) becomes the new state's.
  void SetState(const NavState& s);
  /// Forgets the previous increment (after a gap in the data).
  void ResetHistory() { have_prev_ = false; }

  const EarthModel& earth() const { return earth_; }
  const MechanizationOptions& options() const { return options_; }

  /// Velocity increment of the last step in n (m/s) without gravity and Coriolis: the specific
  /// force integrated over the step, C_nb f_b T. Filters build their transition from it.
  const Eigen::Vector3d& last_dv_n() const { return last_dv_n_; }

 private:
  MechanizationOptions options_;
  EarthModel earth_;
  LinearizedGravity gravity_;  ///< full model only
  NavState state_;
  double held_height_ = 0.0;  ///< m (or the down coordinate in flat mode)
  // Previous interval, for the two-sample corrections and the mid-interval extrapolation.
  bool have_prev_ = false;
  ImuIncrement prev_;
  Eigen::Vector3d prev_dv_n_total_ = Eigen::Vector3d::Zero();  ///< v(k-1) - v(k-2) (m/s)
  Eigen::Vector3d last_dv_n_ = Eigen::Vector3d::Zero();
};

}  // namespace seanav
