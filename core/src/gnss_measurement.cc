#include "seanav/core/gnss_measurement.h"

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"

namespace seanav {

namespace {

// C_nw at the point p_w (the n-frame at the antenna): transpose of C_en there, or I.
Eigen::Matrix3d NedAt(const EarthModel& earth, const Eigen::Vector3d& p_w) {
  if (earth.flat()) return Eigen::Matrix3d::Identity();
  const earth::Geodetic g = earth::EcefToGeodetic(p_w);
  return earth::RotationEcefFromNed(g.lat, g.lon).transpose();
}

}  // namespace

Eigen::Vector3d GnssFixInWorld(const EarthModel& earth, const earth::Geodetic& z) {
  return earth.flat() ? earth.tangent_plane().ToNed(z) : earth::GeodeticToEcef(z);
}

GnssLinearization LinearizeGnssPosition(const EarthModel& earth, const NavState& x,
                                        const Eigen::Vector3d& l_b, const earth::Geodetic& z) {
  return LinearizeGnssPositionWorld(earth, x, l_b, GnssFixInWorld(earth, z));
}

GnssLinearization LinearizeGnssPositionWorld(const EarthModel& earth, const NavState& x,
                                             const Eigen::Vector3d& l_b,
                                             const Eigen::Vector3d& z_w) {
  const WorldState w = ToWorld(earth, x);
  const Eigen::Vector3d ant = AntennaPosition<double>(w.p_w, w.R_wb, l_b);
  const Eigen::Matrix3d C_aw = NedAt(earth, ant);  // n at the antenna, from w
  GnssLinearization L;
  L.y = C_aw * (z_w - ant);
  // dp_n moves p_w by C_wn dp_n; phi_n turns R_wb into C_wn Exp(phi) C_nb, moving the antenna
  // by C_wn (phi x C_nb l) = -C_wn [C_nb l]x phi.
  const Eigen::Matrix3d M = C_aw * w.C_wn;  // = I up to |l| / R
  L.H.block<3, 3>(0, 0) = M;
  L.H.block<3, 3>(0, 6) = -M * so3::Hat(Eigen::Vector3d(x.q_nb * l_b));
  return L;
}

GnssLinearization LinearizeGnssVelocity(const EarthModel& earth, const NavState& x,
                                        const Eigen::Vector3d& l_b, const Eigen::Vector3d& w_ib_b,
                                        const Eigen::Vector3d& z_v) {
  const WorldState w = ToWorld(earth, x);
  const Eigen::Matrix3d C_nb = x.q_nb.toRotationMatrix();
  const Eigen::Vector3d w_eb_b = w_ib_b - C_nb.transpose() * earth.EarthRate(x.pos_llh_or_ned);
  const Eigen::Vector3d v_w = w.C_wn * x.v_n;
  const Eigen::Vector3d v_ant = AntennaVelocity<double>(v_w, w.R_wb, w_eb_b, l_b);
  const Eigen::Matrix3d C_aw = NedAt(earth, AntennaPosition<double>(w.p_w, w.R_wb, l_b));
  GnssLinearization L;
  L.y = z_v - C_aw * v_ant;
  const Eigen::Matrix3d M = C_aw * w.C_wn;
  L.H.block<3, 3>(0, 3) = M;
  // phi turns the lever-arm term R_wb (w_eb_b x l) and, through w_eb_b = w_ib_b - C_bn w_ie_n,
  // the Earth rate seen in b: d(C_nb (w_eb_b x l)) = -[C_nb (w_eb_b x l)]x phi + [C_nb l]x
  // [w_ie_n]x phi.
  const Eigen::Vector3d w_ie_n = earth.EarthRate(x.pos_llh_or_ned);
  L.H.block<3, 3>(0, 6) = -M * (so3::Hat(Eigen::Vector3d(C_nb * w_eb_b.cross(l_b))) -
                                so3::Hat(Eigen::Vector3d(C_nb * l_b)) * so3::Hat(w_ie_n));
  // w_eb_b true = measured - b_g true = estimate - db_g: d(w x l) = -db_g x l = [l]x db_g.
  L.H.block<3, 3>(0, 9) = M * C_nb * so3::Hat(l_b);
  return L;
}

namespace {

GnssPositionFunctor PositionFunctor(const Eigen::Vector3d& l_b) {
  GnssPositionFunctor f;
  f.l_b = l_b;
  return f;
}
GnssVelocityFunctor VelocityFunctor(const Eigen::Vector3d& l_b) {
  GnssVelocityFunctor f;
  f.l_b = l_b;
  return f;
}
void CheckSize(const std::string& kind, const Eigen::VectorXd& z) {
  if (z.size() != 3)
    throw std::invalid_argument("measurement kind " + kind + ": z has " + std::to_string(z.size()) +
                                " components, expected 3");
}

}  // namespace

GnssPositionModel::GnssPositionModel(const Eigen::Vector3d& l_b)
    : AutoDiffMeasurementModel("gnss_position", {"n_m", "e_m", "d_m"}, PositionFunctor(l_b)) {}

Eigen::VectorXd GnssPositionModel::FilterInnovation(const EarthModel& earth, const NominalState& x,
                                                    const MeasurementContext&,
                                                    const Eigen::VectorXd& z,
                                                    Eigen::MatrixXd* H) const {
  CheckSize(kind(), z);
  const GnssLinearization L =
      LinearizeGnssPositionWorld(earth, x.nav, functor().l_b, Eigen::Vector3d(z));
  if (H) *H = L.H;
  return L.y;
}

GnssVelocityModel::GnssVelocityModel(const Eigen::Vector3d& l_b)
    : AutoDiffMeasurementModel("gnss_velocity", {"vn_m_s", "ve_m_s", "vd_m_s"},
                               VelocityFunctor(l_b)) {}

Eigen::VectorXd GnssVelocityModel::FilterInnovation(const EarthModel& earth, const NominalState& x,
                                                    const MeasurementContext& c,
                                                    const Eigen::VectorXd& z,
                                                    Eigen::MatrixXd* H) const {
  CheckSize(kind(), z);
  const GnssLinearization L =
      LinearizeGnssVelocity(earth, x.nav, functor().l_b, c.w_ib_b, Eigen::Vector3d(z));
  if (H) *H = L.H;
  return L.y;
}

}  // namespace seanav
