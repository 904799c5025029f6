// One state algebra for every estimator (docs/conventions.md, "State algebra"): the states, the
// two error conventions, the maps between them, and the conversion to estimator output.
//
//  - The filter's NominalState (NavState + biases) with its 15-element error state
//    dx = [dp_n, dv_n, phi_n, db_g, db_a] (core/error_state.h), true = Retract(x, dx):
//      position displaced by dp_n in the tangent plane at x (EarthModel::Displace, exact:
//      r_e,true = r_e + C_en dp_n), v_n,true = v_n + dv_n (in n at the true position),
//      C_nb,true = Exp(phi_n) C_nb (the attitude error on the n side), biases added.
//  - The smoother's ImuState in the world frame w (ECEF in the WGS-84 model, the flat NED plane
//    in flat-Earth mode) with its tangent d = [dp_w, dtheta_b, dv_w, db_g, db_a],
//    true = TangentRetract(s, d): p_w + dp_w, R_wb Exp(dtheta_b) (body side), v_w + dv_w,
//    biases added.
//  - The maps: ToImuState / ToNominalState between the states (exact, both ways);
//    FilterErrorToTangent / TangentToFilterError between finite errors (exact);
//    TangentFromFilterJacobian, its inverse, and the covariance maps J P J^T. To first order,
//    with dz = D_z dp_n the turn of the n-frame when the position moves by dp_n
//    (D_z = [0 1/(R_E+h) 0; -1/(R_N+h) 0 0; 0 -tan(lat)/(R_E+h) 0], zero in flat Earth):
//      dp_w     = C_wn dp_n
//      dtheta_b = C_bn (phi_n + D_z dp_n)
//      dv_w     = C_wn (dv_n - [v_n]x D_z dp_n)
//      db_g, db_a unchanged.
//    The D_z terms are of order 1/R (1.6e-7 rad per m); at a 20 deg attitude error the maps stay
//    linear in phi_n (tests/core/state_test.cc checks them by central differences and Monte
//    Carlo).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "seanav/core/earth_model.h"
#include "seanav/core/error_state.h"
#include "seanav/core/estimate.h"
#include "seanav/core/time.h"

namespace seanav {

/// The navigation state of the IMU (docs/conventions.md).
struct NavState {
  TimeNs t = 0;  ///< ns
  /// Position in the Earth model's own coordinates, so its meaning depends on the mode (hence the
  /// name): (lat rad, lon rad, h m) in the full Earth model, NED metres from the origin in
  /// flat-Earth mode. Read it through EarthModel (ToGeodetic, Difference) to stay mode-agnostic.
  Eigen::Vector3d pos_llh_or_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             ///< m/s, velocity w.r.t. Earth, in n
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  ///< body to navigation
};

/// IMU biases (docs/conventions.md: measured = true + bias + noise).
struct ImuBias {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< rad/s
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< m/s^2
};

/// The filter's nominal state: navigation state and bias estimates.
struct NominalState {
  NavState nav;
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();  ///< rad/s
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();  ///< m/s^2
};

/// A smoother state in the world frame w: ECEF in the WGS-84 model, the flat NED plane (origin
/// at EarthModelOptions::origin) in flat-Earth mode.
struct ImuState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();             ///< IMU position in w (m)
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  ///< body to w
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< velocity w.r.t. the Earth, in w (m/s)
  ImuBias bias;
};

/// The world-frame quantities of a NavState: p_w (ECEF, or flat NED), R_wb, and C_wn (C_en at
/// the position, or I in flat mode).
struct WorldState {
  Eigen::Vector3d p_w;
  Eigen::Matrix3d R_wb;
  Eigen::Matrix3d C_wn;
};
WorldState ToWorld(const EarthModel& earth, const NavState& x);

// ---- The filter's error state -------------------------------------------------------------

/// true = x (+) dx in the filter's convention (file comment).
NominalState Retract(const EarthModel& earth, const NominalState& x, const Vector15d& dx);
/// dx = a (-) b, the inverse of Retract: Retract(earth, b, ErrorBetween(earth, a, b)) == a.
Vector15d ErrorBetween(const EarthModel& earth, const NominalState& a, const NominalState& b);

// ---- The smoother's tangent ---------------------------------------------------------------

/// s (+) d in the smoother's convention (file comment).
ImuState TangentRetract(const ImuState& s, const Vector15d& d);
/// d = a (-) b with the attitude Log(R_b^T R_a) in (-pi, pi]: the inverse of TangentRetract.
Vector15d TangentBetween(const ImuState& a, const ImuState& b);

// ---- Between the two ----------------------------------------------------------------------

/// The same state in the world frame: p_w, q_wb = C_wn q_nb, v_w = C_wn v_n, biases.
ImuState ToImuState(const EarthModel& earth, const NominalState& x);
/// The inverse, at time t (ImuState carries no time).
NominalState ToNominalState(const EarthModel& earth, const ImuState& s, TimeNs t);

/// The smoother tangent at ToImuState(x) of the state x (+) dx (exact, any size):
/// TangentBetween(ToImuState(Retract(x, dx)), ToImuState(x)).
Vector15d FilterErrorToTangent(const EarthModel& earth, const NominalState& x, const Vector15d& dx);
/// The inverse: the filter error at x of the state ToImuState(x) (+) d.
Vector15d TangentToFilterError(const EarthModel& earth, const NominalState& x, const Vector15d& d);

/// J = d(tangent) / d(filter error) at dx = 0, at x (the file comment's first-order map).
Matrix15d TangentFromFilterJacobian(const EarthModel& earth, const NominalState& x);
/// Its inverse, d(filter error) / d(tangent) at d = 0.
Matrix15d FilterFromTangentJacobian(const EarthModel& earth, const NominalState& x);

/// A filter error covariance at x as a smoother tangent covariance: J P J^T.
Matrix15d FilterCovarianceToTangent(const EarthModel& earth, const NominalState& x,
                                    const Matrix15d& P);
/// A smoother tangent covariance at ToImuState(x) in the filter's convention: J^-1 P (J^-1)^T.
Matrix15d TangentCovarianceToFilter(const EarthModel& earth, const NominalState& x,
                                    const Matrix15d& P_tangent);

// ---- Output -------------------------------------------------------------------------------

/// A nominal state as estimator output (geodetic position, q_nb with qw >= 0), no covariance.
StateEstimate ToEstimate(const EarthModel& earth, const NominalState& x);
/// The same with its error-state covariance (filter convention).
EstimateEpoch ToEstimate(const EarthModel& earth, const NominalState& x, const ErrorCovariance& P);
/// The same for a state with calibration blocks: P is the whole state's covariance (its
/// top-left 15 x 15 becomes EstimateEpoch::P, the calibration block calibration_P) and
/// `calibration` the estimates of the elements after the 15 (P.rows() - 15 of them).
EstimateEpoch ToEstimate(const EarthModel& earth, const NominalState& x, const Eigen::MatrixXd& P,
                         const Eigen::VectorXd& calibration);
/// The inverse: an estimator's output as a nominal state (position in the model's coordinates).
NominalState FromEstimate(const EarthModel& earth, const StateEstimate& e);

}  // namespace seanav
