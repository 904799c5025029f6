// Alignment at sea: the initial estimate when the data set gives none (docs/alignment.md).
//
// A vessel is never at rest, so the attitude comes from motion over a window of GNSS fixes and
// IMU rows, with everything frozen at the window start t0 in an inertially non-rotating copy of
// the n-frame there (n0) and of the body frame there (b0):
//
//   C_nb(t) = C_nn0(t) C_n0b0 C_b0b(t),
//
// C_b0b(t) from the gyros (core's strapdown mechanization in a gravity-free, non-rotating
// frame), C_n0n(t) = C_ne(t0) Rz(w_ie (t - t0)) C_en(t) from the GNSS positions, and C_n0b0 the
// one unknown. Multiplying v_n' = C_nb f_b - (2 w_ie + w_en) x v_n + g_n by C_n0n and using
// (C_n0n)' = C_n0n [w_ie + w_en]x gives (C_n0n v_n)' = C_n0n (g_n - w_ie x v_n) + C_n0b0 C_b0b f_b,
// integrated from t0 (the velocity integration formula of Wu & Pan, "Velocity/position
// integration formula part I: application to in-flight coarse alignment", IEEE Trans. AES
// 49(2), 2013, and Silson, "Coarse alignment of a ship's strapdown inertial attitude reference
// system using velocity loci", IEEE Trans. IM 60(6), 2011; derived here again with the antenna
// lever arm on the body side):
//
//   velocity form (fixes with velocity):
//     y(t) = C_n0n(t) v_ant(t) - G(t),          G(t) = int_t0^t C_n0n (g_n - w_ie_n x v_n) ds
//     a(t) = int_t0^t C_b0b f_b ds + C_b0b(t) (w_ib_b(t) x l_b)
//     y(t) = C_n0b0 a(t) + v_n(t0)                                  (v_n(t0) unknown)
//   position form (fixes without velocity; Wu & Pan's position integration formula):
//     y(t) = int_t0^t C_n0n v_ant ds - int_t0^t G ds,   the first integral from the ECEF
//            positions: C_ne(t0) [Rz(w t) dr_e(t) - w int Rz(w s) [z]x dr_e(s) ds], dr_e = r_e -
//            r_e(t0)
//     a(t) = int_t0^t int_t0^s C_b0b f_b du ds + C_b0b(t) l_b
//     y(t) = C_n0b0 a(t) + c + v_n(t0) (t - t0)                     (c, v_n(t0) unknown)
//
// The unknown constant (and the unknown initial velocity times t) are eliminated exactly by
// projecting them out of both sides (for fixed C_n0b0 they are a linear least-squares fit, and
// the rest of the cost keeps Wahba's form because tr(C A P A^T C^T) does not depend on C). What
// remains is Wahba's problem min sum |y_k - C a_k|^2 over the fixes, solved by the SVD of
// B = sum y_k a_k^T (Markley, "Attitude determination using vector observations and the
// singular value decomposition", J. Astronaut. Sci. 36(3), 1988). Its covariance, in n0 and
// on the left (the filter's phi convention), is sigma^2 (sum [C a_k]x^T [C a_k]x)^-1 with sigma
// the residual's RMS per component (Gauss-Newton at the optimum). The IMU's turn-on biases do
// not show in the residual (a constant accelerometer bias is absorbed by a tilt of b_a / g; a
// gyro bias turns the integrated gravity progressively): their effect is added as a consider
// covariance, sum_i phi_i phi_i^T over the attitude changes phi_i at the window's end when the
// rows are corrected by one prior sigma of bias on axis i (6 re-solves). Gyro white noise over
// the window and the unmodelled errors the data set states are added on top.
//
// Neglected: the Earth-rate part of the lever-arm rate (w_ie |l_b| < 4e-4 m/s at 5 m) and, in
// the position form, its integral (< 0.03 m over 60 s); the n-frame at the antenna against the
// one at the IMU (|l_b| / R ~ 1e-6 rad).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "seanav/core/dataset.h"
#include "seanav/core/time.h"

namespace seanav {

enum class AlignmentMethod {
  kGiven,     ///< keep the data set's initial estimate (DatasetInfo::initial) as it is
  kWahba,     ///< in-motion alignment over the window (falls back to kLevelCog when degenerate)
  kLevelCog,  ///< levelling from the specific force, yaw from the course over ground
};

/// "given", "wahba", "level_cog".
const char* AlignmentMethodName(AlignmentMethod m);
/// Parses a name of AlignmentMethodName; false if unknown.
bool ParseAlignmentMethod(const std::string& name, AlignmentMethod* m);

struct AlignmentOptions {
  /// What to do (default given: a data set's own initial estimate, when it has one, is kept; a
  /// real log without one must ask for wahba or level_cog).
  AlignmentMethod method = AlignmentMethod::kGiven;
  /// s, from the first IMU row's time to the end of the window (default 60). The estimate is
  /// for the last fix in it (causal: the estimator starts there).
  double window = 60.0;
  /// m/s: the course over ground of a fix is used only at this speed or more (default 1).
  double min_speed = 1.0;
  /// rad: 1-sigma of the heading minus the course over ground (leeway, current, wave sway not
  /// averaged out), the level_cog yaw sigma (default 10 deg).
  double leeway_sigma = 10.0 * earth::kDegToRad;
  /// rad: wahba falls back to level_cog when its yaw sigma exceeds this (default: 0, which
  /// means leeway_sigma, i.e. whenever the fallback would report the smaller yaw sigma).
  double max_yaw_sigma = 0.0;
  /// rad: the smallest attitude sigma reported on each axis (default 0.05 deg).
  double min_attitude_sigma = 0.05 * earth::kDegToRad;

  std::string Validate() const;  ///< empty if valid, else what is wrong
};

/// What the alignment found: the initial estimate at t_end and how it was obtained.
struct AlignmentResult {
  InitialEstimate initial;  ///< at initial.t = t_end; biases 0 with the data set's prior sigmas
  AlignmentMethod requested = AlignmentMethod::kGiven;
  AlignmentMethod used = AlignmentMethod::kGiven;  ///< differs from requested after a fallback
  std::string note;       ///< why a fallback happened, or which form (velocity / position) was used
  TimeNs t_start = 0;     ///< the window's first fix (time of validity, ns)
  TimeNs t_end = 0;       ///< the window's last fix: the start of the estimator (ns)
  std::size_t fixes = 0;  ///< fixes in the window
  bool velocity_form = false;  ///< the velocity form (fixes with velocity) or the position form
  // Wahba diagnostics (zero for given and level_cog without a Wahba solve).
  double residual_rms = 0.0;  ///< m/s (velocity form) or m (position form), per component
  /// Singular values of the attitude profile matrix B = sum y_k a_k^T (descending; units of
  /// y times a). The third one near zero means the vectors span a plane or a line.
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();
  /// rad: the Wahba solution's yaw sigma before any fallback (heading observability: large in
  /// straight cruise at constant speed, where the vectors are nearly parallel to gravity).
  double wahba_yaw_sigma = 0.0;
  // level_cog diagnostics.
  /// rad: the tilt the mean kinematic acceleration over the window can cause in levelling,
  /// |dv_h| / (g T) with dv_h the horizontal velocity change over the window.
  double level_tilt_bound = 0.0;
  std::size_t cog_fixes = 0;  ///< fixes whose course over ground was used
};

/// Aligns from the data set's IMU rows and GNSS fixes (its info.initial is used only by
/// kGiven). Throws std::invalid_argument for invalid options, too few fixes in the window (3
/// at least; 4 in the position form), IMU rows that do not cover the window, or (level_cog,
/// also as fallback) no fix at min_speed.
AlignmentResult Align(const Dataset& data, const AlignmentOptions& options);

/// What ApplyAlignment dropped.
struct AlignmentDropped {
  std::size_t imu = 0;     ///< IMU rows ending at or before the start
  std::size_t gnss = 0;    ///< fixes stamped at or before the start
  std::size_t series = 0;  ///< rows of the further measurement series at or before the start
};

/// Makes `data` start at the alignment: info.initial = result.initial; IMU rows ending at or
/// before initial.t, fixes and series rows stamped at or before it are removed (the estimators
/// do not use them; ReadDataset requires IMU rows after the initial time). The truth is kept.
/// Returns the counts removed. Nothing is done for a kGiven result at the data set's own time.
AlignmentDropped ApplyAlignment(const AlignmentResult& result, Dataset* data);

}  // namespace seanav
