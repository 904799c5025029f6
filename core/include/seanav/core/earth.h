// WGS-84 Earth model: constants, radii of curvature, normal gravity, Earth and transport rates,
// geodetic <-> ECEF <-> local NED. Templated on the scalar where autodiff needs it.
//
// Frames (docs/conventions.md): e = ECEF, n = local-level North-East-Down at the point, b = body
// Forward-Right-Down. Latitude and longitude in rad inside (degrees only at file edges), heights
// above the ellipsoid in m.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace seanav::earth {

/// WGS-84 defining and derived constants. Source: NIMA TR8350.2, 3rd ed. (2000), Tables 3.1-3.4.
namespace wgs84 {
inline constexpr double kA = 6378137.0;                   ///< semi-major axis (m)
inline constexpr double kF = 1.0 / 298.257223563;         ///< flattening
inline constexpr double kOmegaIe = 7.292115e-5;           ///< Earth rotation rate (rad/s)
inline constexpr double kGM = 3.986004418e14;             ///< gravitational constant (m^3/s^2)
inline constexpr double kB = kA * (1.0 - kF);             ///< semi-minor axis (m)
inline constexpr double kE2 = kF * (2.0 - kF);            ///< first eccentricity squared
inline constexpr double kEp2 = kE2 / (1.0 - kE2);         ///< second eccentricity squared
inline constexpr double kGammaE = 9.7803253359;           ///< normal gravity at the equator (m/s^2)
inline constexpr double kSomiglianaK = 0.00193185265241;  ///< k = b gamma_p / (a gamma_e) - 1
inline constexpr double kM = 0.00344978650684;            ///< m = omega^2 a^2 b / GM
}  // namespace wgs84

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Geodetic position: latitude and longitude (rad), height above the ellipsoid (m).
template <typename T>
struct GeodeticT {
  T lat{0};  ///< rad, geodetic latitude, [-pi/2, pi/2]
  T lon{0};  ///< rad, (-pi, pi]
  T h{0};    ///< m above the WGS-84 ellipsoid
};
using Geodetic = GeodeticT<double>;

/// Radii of curvature (m): meridian R_N and prime vertical R_E.
template <typename T>
struct RadiiT {
  T meridian;        ///< R_N = a (1 - e^2) / (1 - e^2 sin^2 lat)^(3/2)
  T prime_vertical;  ///< R_E = a / sqrt(1 - e^2 sin^2 lat)
};

template <typename T>
RadiiT<T> Radii(const T& lat) {
  using std::sin;
  using std::sqrt;
  const T s = sin(lat);
  const T d = T(1) - T(wgs84::kE2) * s * s;
  const T sd = sqrt(d);
  return {T(wgs84::kA * (1.0 - wgs84::kE2)) / (d * sd), T(wgs84::kA) / sd};
}

/// Geodetic to ECEF (m). Groves, "Principles of GNSS, Inertial, and Multisensor Integrated
/// Navigation Systems", 2nd ed. (2013), Eq. 2.112.
template <typename T>
Vec3<T> GeodeticToEcef(const GeodeticT<T>& g) {
  using std::cos;
  using std::sin;
  const T RE = Radii(g.lat).prime_vertical;
  const T cl = cos(g.lat);
  return Vec3<T>((RE + g.h) * cl * cos(g.lon), (RE + g.h) * cl * sin(g.lon),
                 (RE * T(1.0 - wgs84::kE2) + g.h) * sin(g.lat));
}

/// ECEF (m) to geodetic. Bowring's iteration on the reduced latitude (Bowring 1976, Survey
/// Review 23(181)), run a fixed 4 times (cubic convergence: below 1e-15 rad from the surface up to
/// far beyond LEO); the height from h = p cos(lat) + z sin(lat) - a sqrt(1 - e^2 sin^2 lat), which
/// is well conditioned at the poles and the equator alike. Not meant for points within ~40 km of
/// the Earth's centre.
template <typename T>
GeodeticT<T> EcefToGeodetic(const Vec3<T>& r) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T p = sqrt(r.x() * r.x() + r.y() * r.y());
  const T a(wgs84::kA), b(wgs84::kB);
  T beta = atan2(r.z(), T(1.0 - wgs84::kF) * p);
  T lat = beta;
  for (int i = 0; i < 4; ++i) {
    const T sb = sin(beta), cb = cos(beta);
    lat = atan2(r.z() + T(wgs84::kEp2) * b * sb * sb * sb, p - T(wgs84::kE2) * a * cb * cb * cb);
    beta = atan2(T(1.0 - wgs84::kF) * sin(lat), cos(lat));
  }
  GeodeticT<T> g;
  g.lat = lat;
  g.lon = atan2(r.y(), r.x());
  const T sl = sin(lat);
  g.h = p * cos(lat) + r.z() * sl - a * sqrt(T(1) - T(wgs84::kE2) * sl * sl);
  return g;
}

/// Rotation C_en taking n-frame (NED at lat, lon) vectors into ECEF: its columns are the north,
/// east and down unit vectors expressed in e. Groves Eq. 2.150 (transposed).
template <typename T>
Mat3<T> RotationEcefFromNed(const T& lat, const T& lon) {
  using std::cos;
  using std::sin;
  const T sl = sin(lat), cl = cos(lat), so = sin(lon), co = cos(lon);
  Mat3<T> C;
  C << -sl * co, -so, -cl * co,  //
      -sl * so, co, -cl * so,    //
      cl, T(0), -sl;
  return C;
}

/// Earth rotation rate expressed in n (rad/s): [W cos(lat), 0, -W sin(lat)].
template <typename T>
Vec3<T> EarthRateNed(const T& lat) {
  using std::cos;
  using std::sin;
  return Vec3<T>(T(wgs84::kOmegaIe) * cos(lat), T(0), T(-wgs84::kOmegaIe) * sin(lat));
}

/// Transport rate omega_en^n (rad/s) of the NED frame over the ellipsoid for velocity v_n (m/s):
/// [v_E/(R_E+h), -v_N/(R_N+h), -v_E tan(lat)/(R_E+h)]. Groves Eq. 5.44.
template <typename T>
Vec3<T> TransportRateNed(const T& lat, const T& h, const Vec3<T>& v_n) {
  using std::tan;
  const RadiiT<T> r = Radii(lat);
  return Vec3<T>(v_n(1) / (r.prime_vertical + h), -v_n(0) / (r.meridian + h),
                 -v_n(1) * tan(lat) / (r.prime_vertical + h));
}

/// Somigliana's closed form of normal gravity on the ellipsoid (m/s^2), exact at h = 0:
/// gamma = gamma_e (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat). TR8350.2 Eq. 4-1.
template <typename T>
T SomiglianaGravity(const T& lat) {
  using std::sin;
  using std::sqrt;
  const T s2 = sin(lat) * sin(lat);
  return T(wgs84::kGammaE) * (T(1) + T(wgs84::kSomiglianaK) * s2) / sqrt(T(1) - T(wgs84::kE2) * s2);
}

/// Somigliana with the usual second-order height correction (TR8350.2 Eq. 4-3):
/// gamma_h = gamma (1 - 2/a (1 + f + m - 2 f sin^2 lat) h + 3 h^2 / a^2), magnitude in m/s^2.
/// A textbook approximation: up to 1.1e-8 relative at 1 km (at the equator; 5e-9 at 45 deg) and
/// 7e-8 at 10 km against the exact field, and it
/// ignores the small northward component at height. The mechanization uses NormalGravityNed.
template <typename T>
T SomiglianaGravityWithHeight(const T& lat, const T& h) {
  using std::sin;
  const T s2 = sin(lat) * sin(lat);
  const double a = wgs84::kA, f = wgs84::kF;
  return SomiglianaGravity(lat) * (T(1) - T(2.0 / a) * (T(1 + f + wgs84::kM) - T(2 * f) * s2) * h +
                                   T(3.0 / (a * a)) * h * h);
}

namespace internal {
/// q(u) = 1/2 [(1 + 3 u^2/E^2) atan(E/u) - 3 u/E] and q'(u) = 3 (1 + u^2/E^2)(1 - u/E atan(E/u)) -
/// 1 of the normal gravity field, as series in x = E/u (x < 0.083 near the Earth). The closed forms
/// subtract numbers ~40 to get ~1e-4 and keep only ~1e-10 relative; the series (from atan x = sum
/// (-1)^j x^(2j+1)/(2j+1)) are
///   q  = sum_{k>=1} (-1)^(k+1) 2k x^(2k+1) / ((2k+1)(2k+3)),
///   q' = sum_{k>=1} (-1)^(k+1) 6 x^(2k)   / ((2k+1)(2k+3)),
/// and 12 terms leave x^24 < 1e-26 of the first.
template <typename T>
void EllipsoidalQ(const T& x, T* q, T* qp) {
  const T x2 = x * x;
  T pw = x2;  // x^(2k)
  *q = T(0);
  *qp = T(0);
  for (int k = 1; k <= 12; ++k) {
    const double sign = (k % 2) ? 1.0 : -1.0;
    const double den = (2.0 * k + 1.0) * (2.0 * k + 3.0);
    *q += T(sign * 2.0 * k / den) * pw * x;
    *qp += T(sign * 6.0 / den) * pw;
    pw *= x2;
  }
}
}  // namespace internal

/// Normal gravity (gravitation of the level ellipsoid plus centrifugal) at an ECEF point, in ECEF
/// (m/s^2), in closed form through ellipsoidal coordinates (u, beta, lambda). At h = 0 it equals
/// Somigliana's formula; above the surface it is exact, with no series in h. Formulas:
/// NIMA TR8350.2 (2000) Sec. 4.2, Eqs. 4-4 to 4-10; Hofmann-Wellenhof & Moritz, "Physical
/// Geodesy" (2006) Sec. 2.7-2.8. Valid outside the focal disc (u > 0), i.e. anywhere near Earth.
template <typename T>
Vec3<T> NormalGravityEcef(const Vec3<T>& r) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double a = wgs84::kA, b = wgs84::kB, w2 = wgs84::kOmegaIe * wgs84::kOmegaIe;
  const double E2 = a * a - b * b;
  const double E = std::sqrt(E2);
  const T p2 = r.x() * r.x() + r.y() * r.y();
  const T p = sqrt(p2);
  const T s = p2 + r.z() * r.z() - T(E2);
  // u^2 = 1/2 s (1 + sqrt(1 + 4 E^2 z^2 / s^2)), written without dividing by s.
  const T u2 = T(0.5) * (s + sqrt(s * s + T(4.0 * E2) * r.z() * r.z()));
  const T u = sqrt(u2);
  const T ue = sqrt(u2 + T(E2));  // sqrt(u^2 + E^2)
  const T beta = atan2(r.z() * ue, u * p);
  const T sb = sin(beta), cb = cos(beta);
  const T w = sqrt((u2 + T(E2) * sb * sb) / (u2 + T(E2)));
  double q0, qp0;  // q at the surface (u = b)
  internal::EllipsoidalQ(E / b, &q0, &qp0);
  T q, qp;
  internal::EllipsoidalQ(T(E) / u, &q, &qp);
  const T gamma_u =
      -(T(wgs84::kGM) / (u2 + T(E2)) +
        T(w2 * a * a * E) / (u2 + T(E2)) * (qp / T(q0)) * (T(0.5) * sb * sb - T(1.0 / 6.0)) -
        T(w2) * u * cb * cb) /
      w;
  // Component along +e_beta (towards increasing beta, i.e. north). Written with this sign the
  // field agrees with GeographicLib's NormalGravity to 1e-13 (tests/core/earth_test.cc).
  const T gamma_beta = (T(w2 * a * a) / ue * (q / T(q0)) - T(w2) * ue) * sb * cb / w;
  // Unit vectors of u and beta in the meridian plane (rho = distance from the axis, z).
  const T eu_rho = u * cb / (w * ue), eu_z = sb / w;
  const T eb_rho = -sb / w, eb_z = u * cb / (w * ue);
  const T g_rho = gamma_u * eu_rho + gamma_beta * eb_rho;
  const T g_z = gamma_u * eu_z + gamma_beta * eb_z;
  // Longitude direction: at the axis (p = 0) g_rho is 0 anyway.
  const T cl = p > T(0) ? T(r.x() / p) : T(1);
  const T sl = p > T(0) ? T(r.y() / p) : T(0);
  return Vec3<T>(g_rho * cl, g_rho * sl, g_z);
}

/// Normal gravity in the n-frame (NED, m/s^2) at latitude lat (rad) and height h (m): mainly down,
/// with a small north component at height (-8.1e-6 m/s^2 at 45 deg, 1 km). Exact (see
/// NormalGravityEcef); independent of longitude.
template <typename T>
Vec3<T> NormalGravityNed(const T& lat, const T& h) {
  using std::cos;
  using std::sin;
  GeodeticT<T> g;
  g.lat = lat;
  g.lon = T(0);
  g.h = h;
  const Vec3<T> ge = NormalGravityEcef(GeodeticToEcef(g));  // in the x-z (meridian) plane
  const T sl = sin(lat), cl = cos(lat);
  // North = (-sin lat, cos lat) and down = (-cos lat, -sin lat) in (rho, z).
  return Vec3<T>(-sl * ge.x() + cl * ge.z(), T(0), -cl * ge.x() - sl * ge.z());
}

/// A local tangent plane: NED axes fixed at an origin, Cartesian metres. Used for flat-Earth
/// scenarios and for displaying tracks; position *errors* use the tangent plane at the true point.
class LocalNed {
 public:
  LocalNed() : LocalNed(Geodetic{}) {}
  explicit LocalNed(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  /// NED coordinates (m) of a geodetic point, and back.
  Eigen::Vector3d ToNed(const Geodetic& g) const;
  Geodetic FromNed(const Eigen::Vector3d& p_n) const;
  /// NED coordinates (m) of an ECEF point (m), and back.
  Eigen::Vector3d EcefToNed(const Eigen::Vector3d& r_e) const;
  Eigen::Vector3d NedToEcef(const Eigen::Vector3d& p_n) const;
  /// C_en at the origin.
  const Eigen::Matrix3d& C_en() const { return C_en_; }

 private:
  Geodetic origin_;
  Eigen::Vector3d r0_e_;  ///< origin in ECEF (m)
  Eigen::Matrix3d C_en_;
};

/// Position difference a - b in metres north, east, down, in the tangent plane at b (exact for
/// any separation: the ECEF difference rotated into n at b).
Eigen::Vector3d NedDifference(const Geodetic& a, const Geodetic& b);

/// Degrees <-> radians, for the file and display edges only.
inline constexpr double kDegToRad = M_PI / 180.0;
inline constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace seanav::earth
