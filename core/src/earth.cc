#include "seanav/core/earth.h"

namespace seanav::earth {

LocalNed::LocalNed(const Geodetic& origin)
    : origin_(origin),
      r0_e_(GeodeticToEcef(origin)),
      C_en_(RotationEcefFromNed(origin.lat, origin.lon)) {}

Eigen::Vector3d LocalNed::ToNed(const Geodetic& g) const { return EcefToNed(GeodeticToEcef(g)); }

Geodetic LocalNed::FromNed(const Eigen::Vector3d& p_n) const {
  return EcefToGeodetic<double>(NedToEcef(p_n));
}

Eigen::Vector3d LocalNed::EcefToNed(const Eigen::Vector3d& r_e) const {
  return C_en_.transpose() * (r_e - r0_e_);
}

Eigen::Vector3d LocalNed::NedToEcef(const Eigen::Vector3d& p_n) const {
  return r0_e_ + C_en_ * p_n;
}

Eigen::Vector3d NedDifference(const Geodetic& a, const Geodetic& b) {
  return RotationEcefFromNed(b.lat, b.lon).transpose() * (GeodeticToEcef(a) - GeodeticToEcef(b));
}

}  // namespace seanav::earth
