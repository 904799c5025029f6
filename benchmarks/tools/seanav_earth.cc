// seanav-earth: the WGS-84 quantities the mechanization uses, at one point.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app_common.h"
#include "seanav/core/earth.h"

namespace po = boost::program_options;
using namespace seanav::earth;

int main(int argc, char** argv) {
  double lat_deg = 45.0, lon_deg = 0.0, h_m = 0.0;
  po::options_description opts(
      "seanav-earth: WGS-84 normal gravity, radii, Earth and Schuler rates at a point\n\n"
      "Usage: seanav-earth [--lat DEG] [--lon DEG] [--height M]\n\nOptions");
  opts.add_options()("help,h", "print this help")("version", "print the version")(
      "lat", po::value(&lat_deg)->default_value(45.0), "geodetic latitude (deg, -90..90)")(
      "lon", po::value(&lon_deg)->default_value(0.0), "longitude (deg)")(
      "height", po::value(&h_m)->default_value(0.0), "height above the ellipsoid (m)");
  po::variables_map vm;
  if (const int rc = seanav::app::ParseCommandLine("seanav-earth", argc, argv, opts, &vm); rc >= 0)
    return rc;
  if (!(std::abs(lat_deg) <= 90.0) || !std::isfinite(lon_deg) || !std::isfinite(h_m)) {
    std::cerr << "seanav-earth: --lat must be in [-90, 90] deg and --lon, --height finite\n";
    return 2;
  }
  const double lat = lat_deg * kDegToRad;
  const Geodetic g{lat, lon_deg * kDegToRad, h_m};
  const Eigen::Vector3d g_n = NormalGravityNed(lat, h_m);
  const auto radii = Radii(lat);
  const Eigen::Vector3d r_e = GeodeticToEcef(g);
  const Geodetic back = EcefToGeodetic(r_e);
  const Eigen::Vector3d w_ie = EarthRateNed(lat);
  // Schuler period 2 pi sqrt(R / g) with R the geometric mean radius at the point.
  const double R = std::sqrt(radii.meridian * radii.prime_vertical) + h_m;
  const double schuler_min = 2.0 * M_PI * std::sqrt(R / g_n.norm()) / 60.0;
  std::printf("point            lat %.6f deg, lon %.6f deg, h %.3f m (WGS-84)\n", lat_deg, lon_deg,
              h_m);
  std::printf("normal gravity   N %.3e  E %.3e  D %.9f m/s^2 (exact closed form)\n", g_n(0), g_n(1),
              g_n(2));
  std::printf("Somigliana+h     %.9f m/s^2 (series height correction, for comparison)\n",
              SomiglianaGravityWithHeight(lat, h_m));
  std::printf("radii            meridian R_N %.3f m, prime vertical R_E %.3f m\n", radii.meridian,
              radii.prime_vertical);
  std::printf("Earth rate in n  N %.6e  E %.6e  D %.6e rad/s\n", w_ie(0), w_ie(1), w_ie(2));
  std::printf("ECEF             x %.4f  y %.4f  z %.4f m\n", r_e(0), r_e(1), r_e(2));
  std::printf("round trip       |geodetic->ECEF->geodetic| error: %.2e m\n",
              (GeodeticToEcef(back) - r_e).norm());
  std::printf("Schuler period   %.2f min; vertical-channel e-folding time sqrt(R/2g) %.1f s\n",
              schuler_min, std::sqrt(R / (2.0 * g_n.norm())));
  return 0;
}
