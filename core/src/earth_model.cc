#include "seanav/core/earth_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace seanav {

std::string EarthModelOptions::Validate() const {
  std::ostringstream err;
  if (!(std::abs(origin.lat) <= M_PI / 2) || !std::isfinite(origin.lon) ||
      !std::isfinite(origin.h)) {
    err << "origin must have |lat| <= pi/2 rad and finite lon, h";
  } else if (flat_earth && !std::isnan(flat_gravity) &&
             !(flat_gravity >= 0.0 && flat_gravity < 20.0)) {
    err << "flat_gravity must be NaN (normal gravity at the origin) or in [0, 20) m/s^2, got "
        << flat_gravity;
  }
  return err.str();
}

EarthModel::EarthModel(const EarthModelOptions& options)
    : options_(options), plane_(options.origin) {
  if (const std::string e = options.Validate(); !e.empty()) {
    throw std::invalid_argument("EarthModelOptions: " + e);
  }
  const double g = std::isnan(options.flat_gravity)
                       ? earth::NormalGravityNed(options.origin.lat, options.origin.h).norm()
                       : options.flat_gravity;
  flat_g_n_ = Eigen::Vector3d(0.0, 0.0, g);
}

Eigen::Vector3d EarthModel::Gravity(const Eigen::Vector3d& pos_llh_or_ned) const {
  return flat() ? flat_g_n_ : earth::NormalGravityNed(pos_llh_or_ned(0), pos_llh_or_ned(2));
}

Eigen::Vector3d EarthModel::EarthRate(const Eigen::Vector3d& pos_llh_or_ned) const {
  return flat() ? Eigen::Vector3d::Zero() : earth::EarthRateNed(pos_llh_or_ned(0));
}

Eigen::Vector3d EarthModel::TransportRate(const Eigen::Vector3d& pos_llh_or_ned,
                                          const Eigen::Vector3d& v_n) const {
  return flat() ? Eigen::Vector3d::Zero()
                : earth::TransportRateNed(pos_llh_or_ned(0), pos_llh_or_ned(2), v_n);
}

Eigen::Vector3d EarthModel::Displace(const Eigen::Vector3d& pos_llh_or_ned,
                                     const Eigen::Vector3d& dp_n) const {
  if (flat()) return pos_llh_or_ned + dp_n;
  const earth::Geodetic g = ToGeodetic(pos_llh_or_ned);
  const Eigen::Vector3d r =
      earth::GeodeticToEcef(g) + earth::RotationEcefFromNed(g.lat, g.lon) * dp_n;
  return FromGeodetic(earth::EcefToGeodetic(r));
}

Eigen::Vector3d EarthModel::Difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (flat()) return a - b;
  return earth::NedDifference(ToGeodetic(a), ToGeodetic(b));
}

earth::Geodetic EarthModel::ToGeodetic(const Eigen::Vector3d& pos_llh_or_ned) const {
  return flat() ? plane_.FromNed(pos_llh_or_ned)
                : earth::Geodetic{pos_llh_or_ned(0), pos_llh_or_ned(1), pos_llh_or_ned(2)};
}

Eigen::Vector3d EarthModel::FromGeodetic(const earth::Geodetic& g) const {
  return flat() ? plane_.ToNed(g) : Eigen::Vector3d(g.lat, g.lon, g.h);
}

void LinearizedGravity::Refresh(double lat, double h) {
  lat_ref_ = lat;
  h_ref_ = h;
  const earth::RadiiT<double> r = earth::Radii(lat);
  max_dlat_ = 100.0 / (r.meridian + h);
  // Central differences over +-64 m of latitude and +-10 m of height: truncation ~ step^2 g''' and
  // rounding ~ 1e-15 / step, both far below the linearization error itself.
  const double dl = 1e-5, dh = 10.0;
  g_ref_ = earth::NormalGravityNed(lat, h);
  dg_dlat_ =
      (earth::NormalGravityNed(lat + dl, h) - earth::NormalGravityNed(lat - dl, h)) / (2 * dl);
  dg_dh_ = (earth::NormalGravityNed(lat, h + dh) - earth::NormalGravityNed(lat, h - dh)) / (2 * dh);
  valid_ = true;
}

const Eigen::Vector3d& LinearizedGravity::At(double lat, double h) {
  if (!valid_ || std::abs(lat - lat_ref_) > max_dlat_ || std::abs(h - h_ref_) > 10.0)
    Refresh(lat, h);
  g_ = g_ref_ + dg_dlat_ * (lat - lat_ref_) + dg_dh_ * (h - h_ref_);
  return g_;
}

}  // namespace seanav
