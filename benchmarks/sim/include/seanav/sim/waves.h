// Wave-induced vessel motion: a pure, deterministic function of time and the vessel's track, to
// be added to the smooth track of the truth (docs/waves.md).
//
// Long-crested (unidirectional) linear deep-water waves, a sum of N regular components:
//   zeta(x, t) = sum_i a_i cos(phi_i),   phi_i(t) = omega_i t - k_i s(t) + eps_i,  k_i =
//   omega_i^2/g
// zeta the elevation (m, up) at the vessel's rotation centre, s(t) the vessel's displacement
// along the wave propagation direction (m). The encounter frequency is the phase rate,
//   omega_e,i = d(phi_i)/dt = omega_i - k_i ds/dt,   ds/dt = U cos(beta)
// (the encounter frequency of Fossen, "Handbook of Marine Craft Hydrodynamics and Motion
// Control", 2021, Ch. 10; Lloyd, "Seakeeping"), and is continuous whatever the speed and
// heading do.
//
// Conventions (docs/conventions.md): heading psi from north towards east; wave direction chi =
// the direction the waves TRAVEL TOWARDS, from north towards east; relative heading
//   beta = chi - psi:  0 = following seas, 180 deg = head seas, +90 deg = waves travelling
//   towards starboard (coming from port), -90 deg = from starboard.
//
// Each degree of freedom is y(t) = sum_i Re{ a_i T_dof,i(beta(t), omega_e,i(t)) exp(j phi_i(t)) }
// with a complex transfer function T (hull averaging over the length and beam times a
// second-order response in the encounter frequency; see docs/waves.md). T follows the
// instantaneous beta and omega_e, so its time derivatives enter the rates and accelerations:
// all of them are computed exactly by forward-mode differentiation (value, first and second
// time derivative) of the closed form, not by differences.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "seanav/sim/voyage.h"

namespace seanav::sim {

/// The vessel's (simple, linear) response to the waves.
struct WaveResponse {
  double length = 60.0;  ///< m, waterline length L (averaging of heave, pitch, surge, sway, yaw)
  double beam = 12.0;    ///< m, waterline beam B (averaging of heave and roll)
  double roll_period = 10.0;    ///< s, roll natural period
  double roll_damping = 0.1;    ///< roll damping ratio zeta (-), (0, 2]
  double pitch_period = 5.5;    ///< s, pitch natural period
  double pitch_damping = 0.35;  ///< pitch damping ratio (-), (0, 2]
  double heave_period = 5.5;    ///< s, heave natural period
  double heave_damping = 0.5;   ///< heave damping ratio (-), (0, 2]
  double roll_gain = 0.7;   ///< effective-wave-slope factor for roll (-), >= 0 (typically 0.6-0.8;
                            ///< Lloyd, "Seakeeping")
  double surge_gain = 0.5;  ///< fraction of the orbital displacement along the heading (-), >= 0
  double sway_gain = 0.8;   ///< fraction of the orbital displacement across the heading (-), >= 0
  double yaw_gain = 0.3;    ///< fraction of the orbital-displacement "yaw" along the hull (-), >= 0

  std::string Validate() const;  ///< empty if valid
};

/// A sea state and its discretization. Defaults: sea state 4 (SeaStatePreset(4)).
struct SeaState {
  enum class Spectrum { kPiersonMoskowitz, kJonswap };

  double significant_height = 1.875;  ///< m, Hs = 4 sqrt(m0), >= 0 (0 = calm: no motion)
  double peak_period = 8.8;           ///< s, Tp = 2 pi / omega_p, > 0
  Spectrum spectrum = Spectrum::kPiersonMoskowitz;
  double gamma = 3.3;       ///< JONSWAP peak enhancement (-), [1, 10]; unused for PM
  double direction = 0.0;   ///< rad, chi: direction the waves travel TOWARDS, from north to east
  int num_components = 60;  ///< N frequency components, [1, 10000]
  double min_frequency_ratio = 0.5;  ///< lowest frequency / omega_p (-), > 0
  double max_frequency_ratio = 4.0;  ///< highest frequency / omega_p (-), > min ratio
  /// Each component's frequency uniform at random inside its bin (a uniform grid repeats every
  /// 2 pi / d_omega). false: bin centres (only for tests that show the repetition).
  bool jitter_frequencies = true;
  WaveResponse vessel;

  std::string Validate() const;  ///< empty if valid
};

/// Sea state number n in 2..8: Hs the middle of the WMO sea-state code's height range
/// (WMO code table 3700, after the Douglas scale), Tp the most probable modal period of the
/// open-ocean North Atlantic table of Lee & Bales (1984) (as tabulated in NATO STANAG 4194).
/// Pierson-Moskowitz spectrum. docs/waves.md has the table. Throws std::invalid_argument for
/// other n.
SeaState SeaStatePreset(int n);

/// One-sided wave spectrum S(omega) (m^2 s / rad) of the sea state before the discretization is
/// normalized (DNV-RP-C205 (2010), Sec. 3.5.5):
///   S_PM(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (w/wp)^-4)
///   S_J(w)  = (1 - 0.287 ln gamma) S_PM(w) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)),
///   sigma = 0.07 (w <= wp), 0.09 (w > wp).
double WaveSpectrum(const SeaState& sea, double omega);

/// The vessel's horizontal track as the waves need it, with the derivatives the second time
/// derivatives of the motion require.
struct WaveTrack {
  double s_along = 0.0;  ///< m, displacement along the wave direction from any fixed origin (N cos
                         ///< chi + E sin chi)
  double s_along_rate = 0.0;   ///< m/s (U cos(beta) for a vessel moving along its heading)
  double s_along_accel = 0.0;  ///< m/s^2
  double s_along_jerk = 0.0;  ///< m/s^3 (enters the accelerations through omega_e's rate of change)
  double heading = 0.0;       ///< rad, psi
  double heading_rate = 0.0;  ///< rad/s
  double heading_accel = 0.0;  ///< rad/s^2
};

/// One degree of freedom and its time derivatives.
struct WaveDof {
  double value = 0.0;  ///< rad or m
  double rate = 0.0;   ///< d/dt (rad/s or m/s)
  double accel = 0.0;  ///< d2/dt2 (rad/s^2 or m/s^2)
};

/// Wave-induced motion of the rotation centre relative to the smooth track. Angles are Euler
/// offsets: the attitude becomes C_nb = Rz(psi + yaw) Ry(pitch) Rx(roll) (roll + starboard
/// down, pitch + bow up, yaw + bow to starboard). Displacements are in the track's horizontal
/// heading frame: surge along psi, sway to starboard (psi + 90 deg), heave down. Their
/// derivatives are derivatives of these components (the frame turns with psi; see OffsetN).
struct WaveState {
  WaveDof roll, pitch, yaw;    ///< rad
  WaveDof surge, sway, heave;  ///< m
  WaveDof elevation;           ///< m, up: the undisturbed wave elevation at the rotation centre
};

/// One regular wave component.
struct WaveComponent {
  double omega = 0.0;      ///< rad/s, absolute (earth-fixed) frequency
  double k = 0.0;          ///< rad/m, deep-water wave number omega^2 / g
  double amplitude = 0.0;  ///< m
  double phase = 0.0;      ///< rad, eps_i in [0, 2 pi)
};

/// The part of the wave motion that depends on the track alone (heading, the rate along the wave
/// direction, and their derivatives): for each component and degree of freedom the complex
/// coefficients B0, B1, B2 of value, rate and acceleration, y^(n)(t) = Re{B_n e^{j phi(t)}}.
/// They cost about 7 times an evaluation from them (bench_simulator, BM_WaveAt), and stay the same
/// while the track's heading and speed do (a straight leg at constant speed), so WaveMotion::At
/// keeps them here and recomputes them only when one of those inputs changes. Not thread-safe: one
/// per thread.
class WaveCoefficients {
 public:
  /// True if the coefficients were computed for exactly this track's heading and rates (by the
  /// WaveMotion that computed them last; another recomputes them).
  bool Matches(const WaveTrack& track) const;

 private:
  friend class WaveMotion;
  static constexpr int kDofs = 7;             ///< elevation, heave, pitch, roll, surge, sway, yaw
  static constexpr int kTerms = 3 * kDofs;    ///< value, rate, acceleration of each
  static constexpr int kStride = 2 * kTerms;  ///< real parts, then imaginary parts
  bool valid_ = false;
  const class WaveMotion* owner_ = nullptr;  ///< the motion they were computed for
  std::array<double, 6> key_{};
  std::vector<double> b_;          ///< kStride per component
  std::vector<double> hull_;       ///< per component: the jets of sinc and G over length and beam
  std::vector<double> cos_, sin_;  ///< scratch: e^{j phi} per component
};

/// e^{j phi_i} of every component at one time and displacement along the wave direction,
/// computed exactly: an anchor from which WaveMotion::At rotates the phases to a nearby time
/// instead of evaluating every sine and cosine again.
struct WavePhases {
  double t = 0.0;        ///< s
  double s_along = 0.0;  ///< m
  std::vector<double> cos, sin;
};

class WaveMotion {
 public:
  /// Draws the components from the seed: for i = 0..N-1, first the bin offset u_i (always
  /// drawn; unused when jitter_frequencies is false), then the phase eps_i = 2 pi U, from one
  /// sim::Rng. omega_i = omega_lo +
  /// (i + u_i) d_omega, a_i = sqrt(2 S(omega_i) d_omega), scaled so that sum a_i^2 / 2 = Hs^2/16
  /// exactly. Throws std::invalid_argument if sea.Validate() fails.
  WaveMotion(const SeaState& sea, std::uint64_t seed);

  /// The wave-induced motion at time t (s) for the vessel's track at t. Smooth in t for smooth
  /// track inputs (up to the < 1e-13 relative switch between series and closed form in the hull
  /// averages); C2 when s_along is C3 and the heading C2 (a Voyage is). Rates and accelerations
  /// are exact derivatives of the values (jets), including the change of the transfer functions
  /// with beta and omega_e.
  WaveState At(double t, const WaveTrack& track) const;
  /// The same, reusing (and, when the track's heading or rates changed, first updating) the
  /// track-dependent coefficients kept in *cache. Equal to At(t, track) to rounding.
  WaveState At(double t, const WaveTrack& track, WaveCoefficients* cache) const;
  /// The same, with the phases rotated from an anchor (Phases) computed near (t, s_along); the
  /// rotation is exact to rounding and used when every phase moved by at most 0.1 rad since the
  /// anchor, the phases are computed afresh otherwise. Null anchor: afresh.
  WaveState At(double t, const WaveTrack& track, WaveCoefficients* cache,
               const WavePhases* anchor) const;
  /// Fills *out with the phases at time t (s) and displacement s_along (m).
  void Phases(double t, double s_along, WavePhases* out) const;

  /// The WaveTrack of a vessel moving at speed U along its heading (no drift), from the Voyage's
  /// TrackPoint and the displacement along the wave direction (which the caller integrates):
  ///   s' = U cos b,  s'' = U' cos b + U psi' sin b,
  ///   s''' = (U'' - U psi'^2) cos b + (2 U' psi' + U psi'') sin b,   b = chi - psi.
  WaveTrack Track(const TrackPoint& p, double s_along) const;

  /// The displacement (surge, sway, heave) rotated into n (NED, m) with its first and second
  /// time derivatives, accounting for the turning heading frame.
  void OffsetN(const WaveState& w, double heading, double heading_rate, double heading_accel,
               double p_n[3], double v_n[3], double a_n[3]) const;

  const SeaState& sea() const { return sea_; }
  const std::vector<WaveComponent>& components() const { return comps_; }
  double bin_width() const { return d_omega_; }  ///< rad/s

 private:
  void Coefficients(const WaveTrack& track, WaveCoefficients* out) const;

  SeaState sea_;
  std::vector<WaveComponent> comps_;
  double d_omega_ = 0.0;
};

}  // namespace seanav::sim
