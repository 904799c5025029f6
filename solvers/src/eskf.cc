#include "seanav/solvers/eskf.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/so3.h"

namespace seanav {
namespace {

using Mat15 = ErrorCovariance;
using Vec15 = Eigen::Matrix<double, 15, 1>;

void Symmetrize(Mat15* P) { *P = 0.5 * (*P + P->transpose()).eval(); }

}  // namespace

std::string FilterOptions::Validate() const {
  if (const std::string e = mechanization.Validate(); !e.empty()) return e;
  if (!noise_from_dataset)
    if (const std::string e = noise.Validate(); !e.empty()) return e;
  if (!(covariance_interval >= 0.0) || covariance_interval > 1.0)
    return "covariance_interval must be in [0, 1] s";
  if (!(gate_probability >= 0.0) || !(gate_probability < 1.0))
    return "gate_probability must be in [0, 1)";
  if (record_for_smoother && !updates) return "record_for_smoother needs updates";
  return {};
}

FilterOptions EskfOptions() { return FilterOptions{}; }

FilterOptions PaperEkfOptions() {
  FilterOptions o;
  o.force_flat_earth = true;    // the paper works in a flat-Earth NED frame
  o.covariance_interval = 0.0;  // P = Phi P Phi^T + Q at every IMU step
  o.second_order = false;       // Phi = I + F dt, Q = Qc dt
  o.use_velocity = false;       // GPS position updates only
  o.use_lever_arm = false;      // the paper's antenna is at the IMU
  o.joseph = false;             // P = (I - K H) P
  o.gate_probability = 0.0;     // no innovation gate
  return o;
}

FilterOptions InsOptions() {
  FilterOptions o;
  o.updates = false;
  return o;
}

ErrorStateFilter::ErrorStateFilter(const FilterOptions& options, const EarthModelOptions& earth,
                                   const NominalState& initial, const ErrorCovariance& P0,
                                   const Eigen::Vector3d& lever_arm_b)
    : opt_(options),
      ins_(
          [&] {
            MechanizationOptions m = options.mechanization;
            m.earth = earth;
            return m;
          }(),
          initial.nav),
      x_(initial),
      P_(P0),
      lever_(options.use_lever_arm ? lever_arm_b : Eigen::Vector3d::Zero()) {
  if (const std::string e = opt_.Validate(); !e.empty())
    throw std::invalid_argument("filter options: " + e);
  const ImuNoiseParams& n = opt_.noise;
  if (const std::string e = n.Validate(); !e.empty())
    throw std::invalid_argument("filter noise: " + e);
  Qc_.block<3, 3>(kVel, kVel).diagonal().setConstant(n.accel_noise * n.accel_noise);
  Qc_.block<3, 3>(kAtt, kAtt).diagonal().setConstant(n.gyro_noise * n.gyro_noise);
  Qc_.block<3, 3>(kBg, kBg).diagonal().setConstant(n.gyro_bias_rw * n.gyro_bias_rw);
  Qc_.block<3, 3>(kBa, kBa).diagonal().setConstant(n.accel_bias_rw * n.accel_bias_rw);
  if (opt_.gate_probability > 0.0)
    gate_ = boost::math::quantile(boost::math::chi_squared(3.0), opt_.gate_probability);
}

ErrorCovariance ErrorStateFilter::ErrorDynamics(const Eigen::Vector3d& f_n,
                                                const Eigen::Matrix3d& C_nb) const {
  Mat15 F = Mat15::Zero();
  F.block<3, 3>(kPos, kVel).setIdentity();
  F.block<3, 3>(kVel, kAtt) = -so3::Hat(f_n);
  F.block<3, 3>(kVel, kBa) = -C_nb;
  F.block<3, 3>(kAtt, kBg) = -C_nb;
  if (earth().flat()) return F;
  const Eigen::Vector3d& p = x_.nav.pos_llh_or_ned;
  const Eigen::Vector3d& v = x_.nav.v_n;
  const double lat = p(0), h = p(2);
  const earth::RadiiT<double> r = earth::Radii(lat);
  const double RN = r.meridian + h, RE = r.prime_vertical + h;
  const double sL = std::sin(lat), cL = std::cos(lat), tL = sL / cL;
  const Eigen::Vector3d w_ie = earth().EarthRate(p);
  const Eigen::Vector3d w_en = earth().TransportRate(p, v);
  const double W = earth::wgs84::kOmegaIe;
  // d w_en / d v_n, with w_en = [vE/RE, -vN/RN, -vE tanL/RE].
  Eigen::Matrix3d Wv = Eigen::Matrix3d::Zero();
  Wv(0, 1) = 1.0 / RE;
  Wv(1, 0) = -1.0 / RN;
  Wv(2, 1) = -tL / RE;
  // d w_ie / d dp and d w_en / d dp (dp north moves latitude by dp_N / RN; dp down lowers h).
  Eigen::Matrix3d Wie_p = Eigen::Matrix3d::Zero(), Wen_p = Eigen::Matrix3d::Zero();
  Wie_p(0, 0) = -W * sL / RN;
  Wie_p(2, 0) = -W * cL / RN;
  Wen_p(2, 0) = -v(1) / (RE * cL * cL) / RN;
  Wen_p(0, 2) = v(1) / (RE * RE);  // d(vE/RE)/dh = -vE/RE^2, dh = -dp_D
  Wen_p(1, 2) = -v(0) / (RN * RN);
  Wen_p(2, 2) = -v(1) * tL / (RE * RE);
  F.block<3, 3>(kAtt, kAtt) = -so3::Hat(Eigen::Vector3d(w_ie + w_en));
  F.block<3, 3>(kAtt, kVel) = -Wv;
  F.block<3, 3>(kAtt, kPos) = -(Wie_p + Wen_p);
  F.block<3, 3>(kVel, kVel) = -so3::Hat(Eigen::Vector3d(2.0 * w_ie + w_en)) + so3::Hat(v) * Wv;
  F.block<3, 3>(kVel, kPos) = so3::Hat(v) * (2.0 * Wie_p + Wen_p);
  // Vertical gravity gradient: g falls by 2 g / R per metre up (Groves Eq. 14.66's F_23).
  const double g = earth().Gravity(p)(2);
  F(kVel + 2, kPos + 2) += 2.0 * g / std::sqrt(r.meridian * r.prime_vertical);
  return F;
}

void ErrorStateFilter::Propagate(const ImuIncrement& inc) {
  ImuIncrement c = inc;
  const double dt = NsToSeconds(inc.dt);
  if (acc_T_ == 0.0) C_start_ = x_.nav.q_nb.toRotationMatrix();
  c.dtheta -= x_.b_g * dt;
  c.dv -= x_.b_a * dt;
  ins_.Step(c);
  x_.nav = ins_.state();
  last_w_ib_b_ = c.dtheta / dt;
  acc_T_ += dt;
  acc_dv_n_ += ins_.last_dv_n();
  if (acc_T_ >= opt_.covariance_interval - 1e-12) FlushCovariance();
}

void ErrorStateFilter::FlushCovariance() {
  if (acc_T_ <= 0.0) return;
  const double T = acc_T_;
  // The biases enter through C_nb, which turns during the sub-interval: use its mean (to second
  // order the average of the ends); the specific force is the sub-interval's mean.
  const Mat15 F = ErrorDynamics(acc_dv_n_ / T, 0.5 * (C_start_ + x_.nav.q_nb.toRotationMatrix()));
  const Mat15 FT = F * T;
  Mat15 Phi = Mat15::Identity() + FT;
  Mat15 Qd;
  if (opt_.second_order) {
    Phi.noalias() += 0.5 * FT * FT;
    const Mat15 FQ = F * Qc_;
    Qd = Qc_ * T + (FQ + FQ.transpose()) * (0.5 * T * T) + FQ * F.transpose() * (T * T * T / 3.0);
  } else {
    Qd = Qc_ * T;
  }
  P_ = Phi * P_ * Phi.transpose() + Qd;
  Symmetrize(&P_);
  if (opt_.record_for_smoother) Phi_acc_ = Phi * Phi_acc_;
  acc_T_ = 0.0;
  acc_dv_n_.setZero();
}

Innovation ErrorStateFilter::Update(const GnssLinearization& L, const Eigen::Vector3d& sigma,
                                    Innovation::Kind kind) {
  FlushCovariance();
  Innovation in;
  in.t = x_.nav.t;
  in.kind = kind;
  in.y = L.y;
  const Eigen::Matrix3d R = sigma.cwiseAbs2().asDiagonal();
  const Eigen::Matrix<double, 15, 3> PHt = P_ * L.H.transpose();
  in.S = L.H * PHt + R;
  const Eigen::LLT<Eigen::Matrix3d> llt(in.S);
  in.nis = L.y.dot(llt.solve(L.y));
  if (gate_ > 0.0 && in.nis > gate_) {
    in.rejected = true;
    return in;
  }
  // K = P H^T (H P H^T + R)^-1
  const Eigen::Matrix<double, 15, 3> K = llt.solve(PHt.transpose()).transpose();
  const Vec15 dx = K * L.y;
  if (opt_.joseph) {
    // P = (I - K H) P (I - K H)^T + K R K^T: stays symmetric positive semi-definite.
    const Mat15 IKH = Mat15::Identity() - K * L.H;
    P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  } else {
    P_ = (Mat15::Identity() - K * L.H) * P_;
  }
  Symmetrize(&P_);
  Inject(dx);
  return in;
}

void ErrorStateFilter::Inject(const Vec15& dx) {
  x_ = Retract(earth(), x_, dx);
  // Reset: the new error phi' = phi - dphi is first-order exact; the second-order reset
  // Jacobian I - [dphi/2]x of the attitude block is applied (Sola 2017, "Quaternion kinematics
  // for the error-state Kalman filter", Eq. 287, for a left error).
  Mat15 G = Mat15::Identity();
  G.block<3, 3>(kAtt, kAtt) += 0.5 * so3::Hat(Eigen::Vector3d(dx.segment<3>(kAtt)));
  P_ = G * P_ * G.transpose();
  ins_.SetState(x_.nav);
}

Innovation ErrorStateFilter::UpdatePosition(const earth::Geodetic& z,
                                            const Eigen::Vector3d& sigma) {
  FlushCovariance();
  return Update(LinearizeGnssPosition(earth(), x_.nav, lever_, z), sigma,
                Innovation::Kind::kPosition);
}

Innovation ErrorStateFilter::UpdateVelocity(const Eigen::Vector3d& z_v,
                                            const Eigen::Vector3d& sigma) {
  FlushCovariance();
  return Update(LinearizeGnssVelocity(earth(), x_.nav, lever_, last_w_ib_b_, z_v), sigma,
                Innovation::Kind::kVelocity);
}

Trajectory RunFilter(const Dataset& d, const FilterOptions& options,
                     std::vector<SmootherEpoch>* smoother) {
  FilterOptions opt = options;
  if (opt.noise_from_dataset) opt.noise = d.info.imu_noise;
  opt.noise_from_dataset = false;
  opt.record_for_smoother = smoother != nullptr;
  EarthModelOptions earth = d.info.earth;
  if (opt.force_flat_earth && !earth.flat_earth) {
    earth.flat_earth = true;
    earth.flat_gravity = std::numeric_limits<double>::quiet_NaN();  // normal gravity at the origin
  }
  NominalState x0;
  ErrorCovariance P0;
  InitialFromDataset(d, earth, &x0, &P0);
  ErrorStateFilter f(opt, earth, x0, P0, d.info.gnss.lever_arm_b);

  Trajectory out;
  out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P()));
  if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
  if (smoother) {
    smoother->clear();
    SmootherEpoch s;
    s.predicted = s.updated = f.state();
    s.P_predicted = s.P_updated = f.P();
    smoother->push_back(s);
  }
  std::size_t gi = 0;
  while (gi < d.gnss.size() && d.gnss[gi].t <= x0.nav.t) ++gi;  // fixes before the start: not used
  TimeNs t_prev = x0.nav.t;
  for (const ImuSample& s : d.imu) {
    const ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
    TimeNs cur = t_prev;
    while (gi < d.gnss.size() && d.gnss[gi].t <= s.t) {
      const GnssFix& fix = d.gnss[gi++];
      if (fix.t > cur) {
        f.Propagate(inc.Part(fix.t - cur));
        cur = fix.t;
      }
      f.FlushCovariance();
      SmootherEpoch se;
      if (smoother) {
        se.predicted = f.state();
        se.P_predicted = f.P();
        se.Phi = f.transition();
      }
      if (opt.updates) {
        if (opt.use_position) out.innovations.push_back(f.UpdatePosition(fix.pos, fix.sigma_pos));
        if (opt.use_velocity && fix.has_velocity)
          out.innovations.push_back(f.UpdateVelocity(fix.v_n, fix.sigma_vel));
      }
      if (smoother) {
        se.updated = f.state();
        se.P_updated = f.P();
        smoother->push_back(se);
        f.ResetTransition();
      }
      out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P()));
    }
    if (s.t > cur) f.Propagate(inc.Part(s.t - cur));
    if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
    t_prev = s.t;
  }
  return out;
}

}  // namespace seanav
