#include "seanav/core/measurement.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/motion_constraints.h"

namespace seanav {

StateView<double> ViewOf(const ImuState& s) {
  StateView<double> x;
  x.p_w = s.p_w;
  x.R_wb = s.q_wb.toRotationMatrix();
  x.v_w = s.v_w;
  x.b_g = s.bias.gyro;
  x.b_a = s.bias.accel;
  return x;
}

MeasurementContext MakeContext(const EarthModel& earth, const ImuState& s,
                               const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& f_b,
                               const ImuBias& bias_removed) {
  MeasurementContext c;
  c.bias_removed = bias_removed;
  c.flat = earth.flat();
  c.earth = &earth;
  c.w_ib_b = w_ib_b;
  c.f_b = f_b;
  if (!c.flat) {
    const earth::Geodetic g = earth::EcefToGeodetic(s.p_w);
    c.C_nw = earth::RotationEcefFromNed(g.lat, g.lon).transpose();
    c.w_ie_w = Eigen::Vector3d(0.0, 0.0, earth::wgs84::kOmegaIe);
  }
  return c;
}

void SetInputNoise(double gyro_noise, double accel_noise, double dt, MeasurementContext* c) {
  if (!(dt > 0.0)) return;
  c->w_ib_b_cov = Eigen::Matrix3d::Identity() * (gyro_noise * gyro_noise / dt);
  c->f_b_cov = Eigen::Matrix3d::Identity() * (accel_noise * accel_noise / dt);
}

Eigen::MatrixXd InputNoiseCovariance(const MeasurementModel& model, const ImuState& s,
                                     const MeasurementContext& c, const Eigen::VectorXd& z) {
  const int m = model.dim();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  for (int input = 0; input < 2; ++input) {
    const Eigen::Matrix3d& cov = input == 0 ? c.w_ib_b_cov : c.f_b_cov;
    if (cov.isZero(0.0)) continue;
    // Steps of the input's own sigma: the innovations are linear in the rates for every kind
    // here, and a step of that size keeps the rounding well below the noise.
    Eigen::MatrixXd J(m, 3);
    for (int k = 0; k < 3; ++k) {
      const double h = std::max(std::sqrt(cov(k, k)), 1e-9);
      MeasurementContext plus = c, minus = c;
      (input == 0 ? plus.w_ib_b : plus.f_b)(k) += h;
      (input == 0 ? minus.w_ib_b : minus.f_b)(k) -= h;
      J.col(k) = (model.Innovation(s, plus, z, nullptr) - model.Innovation(s, minus, z, nullptr)) /
                 (2.0 * h);
    }
    S.noalias() += J * cov * J.transpose();
  }
  return S;
}

Eigen::VectorXd MeasurementModel::FilterInnovation(const EarthModel& earth, const NominalState& x,
                                                   const MeasurementContext& c,
                                                   const Eigen::VectorXd& z,
                                                   Eigen::MatrixXd* H) const {
  if (!H) return Innovation(ToImuState(earth, x), c, z, nullptr);
  Eigen::MatrixXd H_tangent;
  const Eigen::VectorXd y = Innovation(ToImuState(earth, x), c, z, &H_tangent);
  *H = H_tangent * TangentFromFilterJacobian(earth, x);
  return y;
}

Eigen::VectorXd MeasurementModel::InnovationWithLeverArm(const ImuState& s,
                                                         const MeasurementContext& c,
                                                         const Eigen::VectorXd& z,
                                                         const Eigen::Vector3d&,
                                                         Eigen::MatrixXd* H) const {
  if (!H) return Innovation(s, c, z, nullptr);
  Eigen::MatrixXd H15;
  const Eigen::VectorXd y = Innovation(s, c, z, &H15);
  H->setZero(H15.rows(), kErrorStateDim + 3);
  H->leftCols<kErrorStateDim>() = H15;
  return y;
}

namespace {

Eigen::Vector3d LeverArm(const std::string& kind, const MeasurementParams& p) {
  const auto it = p.find("lever_arm_m");
  if (it == p.end()) return Eigen::Vector3d::Zero();
  if (it->second.size() != 3)
    throw std::invalid_argument(kind + ": lever_arm_m needs 3 numbers (m, in b)");
  return Eigen::Vector3d(it->second[0], it->second[1], it->second[2]);
}

std::vector<std::unique_ptr<MeasurementKindInfo>> BuiltInKinds() {
  std::vector<std::unique_ptr<MeasurementKindInfo>> v;
  v.push_back(std::make_unique<MeasurementKindInfo>(MeasurementKindInfo{
      "gnss_position",
      "GNSS antenna position: z in the world frame (ECEF m, or flat NED m), innovation NED (m)",
      3,
      {"n_m", "e_m", "d_m"},
      [](const MeasurementParams& p) -> std::unique_ptr<MeasurementModel> {
        CheckParameterNames("gnss_position", p, {"lever_arm_m"});
        return std::make_unique<GnssPositionModel>(LeverArm("gnss_position", p));
      }}));
  v.push_back(std::make_unique<MeasurementKindInfo>(MeasurementKindInfo{
      "gnss_velocity",
      "GNSS antenna velocity w.r.t. the Earth: z NED (m/s) at the antenna; needs the gyro rate",
      3,
      {"vn_m_s", "ve_m_s", "vd_m_s"},
      [](const MeasurementParams& p) -> std::unique_ptr<MeasurementModel> {
        CheckParameterNames("gnss_velocity", p, {"lever_arm_m"});
        return std::make_unique<GnssVelocityModel>(LeverArm("gnss_velocity", p));
      }}));
  v.push_back(std::make_unique<MeasurementKindInfo>(MeasurementKindOf<ZeroVelocityFunctor>(
      "zero_velocity", "at rest (ZUPT): z = 0, the IMU's velocity w.r.t. the Earth, NED (m/s)",
      {"vn_m_s", "ve_m_s", "vd_m_s"})));
  v.push_back(std::make_unique<MeasurementKindInfo>(MeasurementKindOf<ZeroAngularRateFunctor>(
      "zero_angular_rate",
      "at rest (ZARU): z = the mean gyro reading over a rest window, the bias plus the Earth "
      "rate, body (rad/s)",
      {"wx_rad_s", "wy_rad_s", "wz_rad_s"})));
  v.push_back(std::make_unique<MeasurementKindInfo>(MeasurementKindOf<NonholonomicFunctor>(
      "nonholonomic",
      "a wheeled land vehicle's constraint (NHC): z = 0, the lateral and vertical body velocity "
      "of the point at point_m (b, m) from the IMU (m/s); needs the gyro rate",
      {"vy_m_s", "vz_m_s"}, [](const MeasurementParams& p) {
        CheckParameterNames("nonholonomic", p, {"point_m"});
        NonholonomicFunctor f;
        if (const auto it = p.find("point_m"); it != p.end()) {
          if (it->second.size() != 3)
            throw std::invalid_argument("nonholonomic: point_m needs 3 numbers (m, in b)");
          f.l_b = Eigen::Vector3d(it->second[0], it->second[1], it->second[2]);
        }
        return f;
      })));
  return v;
}

std::vector<std::unique_ptr<MeasurementKindInfo>>& Registry() {
  static std::vector<std::unique_ptr<MeasurementKindInfo>> r = BuiltInKinds();
  return r;
}

}  // namespace

void CheckParameterNames(const std::string& kind, const MeasurementParams& p,
                         const std::vector<std::string>& allowed) {
  for (const auto& kv : p) {
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == kv.first;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw std::invalid_argument(kind + ": unknown parameter '" + kv.first + "' (expected " +
                                  (list.empty() ? std::string("none") : list) + ")");
    }
  }
}

void RegisterMeasurementKind(MeasurementKindInfo info) {
  if (info.kind.empty()) throw std::invalid_argument("RegisterMeasurementKind: empty kind name");
  if (info.dim < 1 || static_cast<int>(info.components.size()) != info.dim)
    throw std::invalid_argument("RegisterMeasurementKind: " + info.kind +
                                ": dim and component names disagree");
  if (!info.make)
    throw std::invalid_argument("RegisterMeasurementKind: " + info.kind + ": no make");
  if (FindMeasurementKind(info.kind))
    throw std::invalid_argument("RegisterMeasurementKind: kind '" + info.kind +
                                "' is already registered");
  Registry().push_back(std::make_unique<MeasurementKindInfo>(std::move(info)));
}

const MeasurementKindInfo* FindMeasurementKind(const std::string& kind) {
  for (const auto& k : Registry())
    if (k->kind == kind) return k.get();
  return nullptr;
}

std::vector<const MeasurementKindInfo*> MeasurementKinds() {
  std::vector<const MeasurementKindInfo*> v;
  for (const auto& k : Registry()) v.push_back(k.get());
  return v;
}

}  // namespace seanav
