// The Earth as the estimators see it: either the full WGS-84 model (rotating, ellipsoidal,
// normal gravity) or the flat-Earth model of the paper (fixed tangent plane, constant gravity,
// no rotation). One options field chooses; nothing is a build flag.
//
// Positions: in the full model a position is (lat rad, lon rad, h m); in flat-Earth mode it is
// NED metres from the origin; such a mode-dependent position is named pos_llh_or_ned everywhere
// (NavState, TruthState, the parameters below). Code outside this class should not read the three
// numbers itself but use ToGeodetic / FromGeodetic / Difference / Displace, which mean the same in
// both modes.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "seanav/core/earth.h"

namespace seanav {

struct EarthModelOptions {
  /// false: WGS-84 with Earth rotation and normal gravity. true: the paper's flat Earth.
  bool flat_earth = false;
  /// Flat-Earth origin (also the point where flat gravity is evaluated); ignored otherwise.
  earth::Geodetic origin;
  /// Flat-Earth gravity, down (m/s^2). NaN (default): normal gravity at the origin. 0 is allowed
  /// (gravity-free tests).
  double flat_gravity = std::numeric_limits<double>::quiet_NaN();

  /// Empty if valid, else what is wrong.
  std::string Validate() const;
};

class EarthModel {
 public:
  explicit EarthModel(const EarthModelOptions& options = {});

  bool flat() const { return options_.flat_earth; }
  const EarthModelOptions& options() const { return options_; }

  /// Gravity in n (m/s^2) at a position.
  Eigen::Vector3d Gravity(const Eigen::Vector3d& pos_llh_or_ned) const;
  /// Earth rate in n (rad/s); zero in flat-Earth mode.
  Eigen::Vector3d EarthRate(const Eigen::Vector3d& pos_llh_or_ned) const;
  /// Transport rate in n (rad/s) for velocity v_n; zero in flat-Earth mode.
  Eigen::Vector3d TransportRate(const Eigen::Vector3d& pos_llh_or_ned,
                                const Eigen::Vector3d& v_n) const;

  /// pos_llh_or_ned (+) dp_n: the position displaced by dp_n (m north, east, down, in the tangent
  /// plane at pos_llh_or_ned). Exact inverse of Difference.
  Eigen::Vector3d Displace(const Eigen::Vector3d& pos_llh_or_ned,
                           const Eigen::Vector3d& dp_n) const;
  /// a (-) b in metres north, east, down, in the tangent plane at b (exact at any distance).
  Eigen::Vector3d Difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  earth::Geodetic ToGeodetic(const Eigen::Vector3d& pos_llh_or_ned) const;
  Eigen::Vector3d FromGeodetic(const earth::Geodetic& g) const;

  /// The flat-Earth tangent plane (valid in both modes; the origin option defines it).
  const earth::LocalNed& tangent_plane() const { return plane_; }

 private:
  EarthModelOptions options_;
  earth::LocalNed plane_;
  Eigen::Vector3d flat_g_n_;
};

/// WGS-84 normal gravity in n (m/s^2), linearized in latitude and height about a reference point
/// that is refreshed when the position has moved more than 100 m horizontally or 10 m vertically
/// from it. The neglected second-order terms are ~ d^2 |d g / R^2| < 3e-9 m/s^2 (0.3 ug), at a
/// tenth of the cost of the closed form (earth::NormalGravityNed) per call. Deterministic: the
/// value depends only on the sequence of positions asked for.
class LinearizedGravity {
 public:
  /// Gravity at latitude lat (rad), height h (m).
  const Eigen::Vector3d& At(double lat, double h);

 private:
  void Refresh(double lat, double h);
  bool valid_ = false;
  double lat_ref_ = 0.0, h_ref_ = 0.0;
  double max_dlat_ = 0.0;  ///< rad, 100 m of latitude
  Eigen::Vector3d g_ref_ = Eigen::Vector3d::Zero(), dg_dlat_ = Eigen::Vector3d::Zero(),
                  dg_dh_ = Eigen::Vector3d::Zero(), g_ = Eigen::Vector3d::Zero();
};

}  // namespace seanav
