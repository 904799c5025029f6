#include "seanav/core/state.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"

namespace seanav {
namespace {

// D_z: the turn of the n-frame (rad, in n) per metre of position change dp_n, at a position in
// the model's coordinates; zero in flat Earth. n turns with latitude and longitude as
// C_en(L + dL, l + dl) = C_en(L, l) Exp([dl cos L, -dL, -dl sin L]), the transport-rate
// relation w_en = [l' cos L, -L', -l' sin L] (Groves 2013, Eq. 5.44) integrated over a step.
Eigen::Matrix3d FrameTurnPerMetre(const EarthModel& earth, const Eigen::Vector3d& pos) {
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  if (earth.flat()) return D;
  const double lat = pos(0), h = pos(2);
  const earth::RadiiT<double> r = earth::Radii(lat);
  const double RN = r.meridian + h, RE = r.prime_vertical + h;
  D(0, 1) = 1.0 / RE;             // dl cos L = dp_E / R_E
  D(1, 0) = -1.0 / RN;            // -dL = -dp_N / R_N
  D(2, 1) = -std::tan(lat) / RE;  // -dl sin L = -dp_E tan L / R_E
  return D;
}

Eigen::Quaterniond Canonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return q;
}

}  // namespace

WorldState ToWorld(const EarthModel& earth, const NavState& x) {
  WorldState w;
  if (earth.flat()) {
    w.p_w = x.pos_llh_or_ned;
    w.C_wn.setIdentity();
  } else {
    const Eigen::Vector3d& p = x.pos_llh_or_ned;
    w.p_w = earth::GeodeticToEcef(earth::Geodetic{p(0), p(1), p(2)});
    w.C_wn = earth::RotationEcefFromNed(p(0), p(1));
  }
  w.R_wb = w.C_wn * x.q_nb.toRotationMatrix();
  return w;
}

NominalState Retract(const EarthModel& earth, const NominalState& x, const Vector15d& dx) {
  NominalState y = x;
  y.nav.pos_llh_or_ned = earth.Displace(x.nav.pos_llh_or_ned, dx.segment<3>(kPos));
  y.nav.v_n += dx.segment<3>(kVel);
  y.nav.q_nb = (so3::ExpQuat(Eigen::Vector3d(dx.segment<3>(kAtt))) * x.nav.q_nb).normalized();
  y.b_g += dx.segment<3>(kBg);
  y.b_a += dx.segment<3>(kBa);
  return y;
}

Vector15d ErrorBetween(const EarthModel& earth, const NominalState& a, const NominalState& b) {
  Vector15d dx;
  dx.segment<3>(kPos) = earth.Difference(a.nav.pos_llh_or_ned, b.nav.pos_llh_or_ned);
  dx.segment<3>(kVel) = a.nav.v_n - b.nav.v_n;
  dx.segment<3>(kAtt) = so3::LogQuat(Eigen::Quaterniond(a.nav.q_nb * b.nav.q_nb.conjugate()));
  dx.segment<3>(kBg) = a.b_g - b.b_g;
  dx.segment<3>(kBa) = a.b_a - b.b_a;
  return dx;
}

ImuState TangentRetract(const ImuState& s, const Vector15d& d) {
  ImuState y = s;
  y.p_w += d.segment<3>(tangent::kPos);
  y.q_wb = (s.q_wb * so3::ExpQuat(Eigen::Vector3d(d.segment<3>(tangent::kAtt)))).normalized();
  y.v_w += d.segment<3>(tangent::kVel);
  y.bias.gyro += d.segment<3>(tangent::kBg);
  y.bias.accel += d.segment<3>(tangent::kBa);
  return y;
}

Vector15d TangentBetween(const ImuState& a, const ImuState& b) {
  Vector15d d;
  d.segment<3>(tangent::kPos) = a.p_w - b.p_w;
  d.segment<3>(tangent::kAtt) = so3::LogQuat(Eigen::Quaterniond(b.q_wb.conjugate() * a.q_wb));
  d.segment<3>(tangent::kVel) = a.v_w - b.v_w;
  d.segment<3>(tangent::kBg) = a.bias.gyro - b.bias.gyro;
  d.segment<3>(tangent::kBa) = a.bias.accel - b.bias.accel;
  return d;
}

ImuState ToImuState(const EarthModel& earth, const NominalState& x) {
  const WorldState w = ToWorld(earth, x.nav);
  ImuState s;
  s.p_w = w.p_w;
  s.q_wb = Canonical(so3::QuatFromMatrix(w.C_wn) * x.nav.q_nb);
  s.v_w = w.C_wn * x.nav.v_n;
  s.bias.gyro = x.b_g;
  s.bias.accel = x.b_a;
  return s;
}

NominalState ToNominalState(const EarthModel& earth, const ImuState& s, TimeNs t) {
  NominalState x;
  x.nav.t = t;
  Eigen::Matrix3d C_wn = Eigen::Matrix3d::Identity();
  if (earth.flat()) {
    x.nav.pos_llh_or_ned = s.p_w;
  } else {
    const earth::Geodetic g = earth::EcefToGeodetic(s.p_w);
    x.nav.pos_llh_or_ned = Eigen::Vector3d(g.lat, g.lon, g.h);
    C_wn = earth::RotationEcefFromNed(g.lat, g.lon);
  }
  x.nav.q_nb = Canonical(so3::QuatFromMatrix(Eigen::Matrix3d(C_wn.transpose())) * s.q_wb);
  x.nav.v_n = C_wn.transpose() * s.v_w;
  x.b_g = s.bias.gyro;
  x.b_a = s.bias.accel;
  return x;
}

Vector15d FilterErrorToTangent(const EarthModel& earth, const NominalState& x,
                               const Vector15d& dx) {
  return TangentBetween(ToImuState(earth, Retract(earth, x, dx)), ToImuState(earth, x));
}

Vector15d TangentToFilterError(const EarthModel& earth, const NominalState& x, const Vector15d& d) {
  const ImuState s = TangentRetract(ToImuState(earth, x), d);
  return ErrorBetween(earth, ToNominalState(earth, s, x.nav.t), x);
}

Matrix15d TangentFromFilterJacobian(const EarthModel& earth, const NominalState& x) {
  const WorldState w = ToWorld(earth, x.nav);
  const Eigen::Matrix3d C_bn = x.nav.q_nb.toRotationMatrix().transpose();
  const Eigen::Matrix3d Dz = FrameTurnPerMetre(earth, x.nav.pos_llh_or_ned);
  Matrix15d J = Matrix15d::Zero();
  J.block<3, 3>(tangent::kPos, kPos) = w.C_wn;
  J.block<3, 3>(tangent::kAtt, kAtt) = C_bn;
  J.block<3, 3>(tangent::kAtt, kPos) = C_bn * Dz;
  J.block<3, 3>(tangent::kVel, kVel) = w.C_wn;
  J.block<3, 3>(tangent::kVel, kPos) = -w.C_wn * so3::Hat(x.nav.v_n) * Dz;
  J.block<3, 3>(tangent::kBg, kBg).setIdentity();
  J.block<3, 3>(tangent::kBa, kBa).setIdentity();
  return J;
}

Matrix15d FilterFromTangentJacobian(const EarthModel& earth, const NominalState& x) {
  // The inverse of the block-triangular map above, written out:
  //   dp_n = C_nw dp_w, phi_n = C_nb dtheta_b - D_z dp_n, dv_n = C_nw dv_w + [v_n]x D_z dp_n.
  const WorldState w = ToWorld(earth, x.nav);
  const Eigen::Matrix3d C_nw = w.C_wn.transpose();
  const Eigen::Matrix3d C_nb = x.nav.q_nb.toRotationMatrix();
  const Eigen::Matrix3d Dz = FrameTurnPerMetre(earth, x.nav.pos_llh_or_ned);
  Matrix15d J = Matrix15d::Zero();
  J.block<3, 3>(kPos, tangent::kPos) = C_nw;
  J.block<3, 3>(kAtt, tangent::kAtt) = C_nb;
  J.block<3, 3>(kAtt, tangent::kPos) = -Dz * C_nw;
  J.block<3, 3>(kVel, tangent::kVel) = C_nw;
  J.block<3, 3>(kVel, tangent::kPos) = so3::Hat(x.nav.v_n) * Dz * C_nw;
  J.block<3, 3>(kBg, tangent::kBg).setIdentity();
  J.block<3, 3>(kBa, tangent::kBa).setIdentity();
  return J;
}

Matrix15d FilterCovarianceToTangent(const EarthModel& earth, const NominalState& x,
                                    const Matrix15d& P) {
  const Matrix15d J = TangentFromFilterJacobian(earth, x);
  const Matrix15d M = J * P * J.transpose();
  return 0.5 * (M + M.transpose());
}

Matrix15d TangentCovarianceToFilter(const EarthModel& earth, const NominalState& x,
                                    const Matrix15d& P_tangent) {
  const Matrix15d J = FilterFromTangentJacobian(earth, x);
  const Matrix15d M = J * P_tangent * J.transpose();
  return 0.5 * (M + M.transpose());
}

StateEstimate ToEstimate(const EarthModel& earth, const NominalState& x) {
  StateEstimate e;
  e.t = x.nav.t;
  e.pos = earth.ToGeodetic(x.nav.pos_llh_or_ned);
  e.v_n = x.nav.v_n;
  e.q_nb = x.nav.q_nb;
  if (e.q_nb.w() < 0.0) e.q_nb.coeffs() *= -1.0;
  e.b_g = x.b_g;
  e.b_a = x.b_a;
  return e;
}

EstimateEpoch ToEstimate(const EarthModel& earth, const NominalState& x, const ErrorCovariance& P) {
  EstimateEpoch e;
  static_cast<StateEstimate&>(e) = ToEstimate(earth, x);
  e.P = P;
  e.has_covariance = true;
  return e;
}

EstimateEpoch ToEstimate(const EarthModel& earth, const NominalState& x, const Eigen::MatrixXd& P,
                         const Eigen::VectorXd& calibration) {
  const Eigen::Index nc = calibration.size();
  if (P.rows() != kErrorStateDim + nc || P.cols() != P.rows())
    throw std::invalid_argument("ToEstimate: a covariance of " + std::to_string(P.rows()) + "x" +
                                std::to_string(P.cols()) + " for 15 + " + std::to_string(nc) +
                                " elements");
  EstimateEpoch e = ToEstimate(earth, x, ErrorCovariance(P.topLeftCorner<15, 15>()));
  if (nc > 0) {
    e.calibration = calibration;
    e.calibration_P = P.bottomRightCorner(nc, nc);
  }
  return e;
}

NominalState FromEstimate(const EarthModel& earth, const StateEstimate& e) {
  NominalState x;
  x.nav.t = e.t;
  x.nav.pos_llh_or_ned = earth.FromGeodetic(e.pos);
  x.nav.v_n = e.v_n;
  x.nav.q_nb = e.q_nb;
  x.b_g = e.b_g;
  x.b_a = e.b_a;
  return x;
}

}  // namespace seanav
