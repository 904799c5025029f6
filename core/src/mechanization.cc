#include "seanav/core/mechanization.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "seanav/core/so3.h"

namespace seanav {

std::string MechanizationOptions::Validate() const {
  if (std::string e = earth.Validate(); !e.empty()) return "earth: " + e;
  if (max_interval <= 0) return "max_interval must be > 0 ns";
  return {};
}

Strapdown::Strapdown(const MechanizationOptions& options, const NavState& initial)
    : options_(options), earth_(options.earth), state_(initial) {
  if (const std::string e = options.Validate(); !e.empty()) {
    throw std::invalid_argument("MechanizationOptions: " + e);
  }
  state_.q_nb.normalize();
  held_height_ = state_.pos_llh_or_ned(2);
}

void Strapdown::SetState(const NavState& s) {
  state_ = s;
  state_.q_nb.normalize();
  held_height_ = state_.pos_llh_or_ned(2);
}

void Strapdown::Step(const ImuIncrement& inc) {
  if (inc.dt <= 0 || inc.dt > options_.max_interval) {
    std::ostringstream os;
    os << "Strapdown::Step: interval " << inc.dt << " ns at t = " << NsToSeconds(state_.t)
       << " s is outside (0, " << options_.max_interval << "] ns";
    throw std::invalid_argument(os.str());
  }
  const double T = NsToSeconds(inc.dt);
  const Eigen::Vector3d& alpha = inc.dtheta;
  const Eigen::Vector3d& dv = inc.dv;

  // Two-sample coning and sculling corrections for a rate varying linearly across the previous
  // and the current interval (lengths Tp and T): factor T^2 / (6 Tp (T + Tp)), 1/12 when equal.
  Eigen::Vector3d beta = Eigen::Vector3d::Zero(), scul = Eigen::Vector3d::Zero();
  double T_prev = T;
  if (have_prev_) {
    T_prev = NsToSeconds(prev_.dt);
    const double k = T * T / (6.0 * T_prev * (T + T_prev));
    if (options_.coning_correction) beta = k * prev_.dtheta.cross(alpha);
    if (options_.sculling_correction) scul = k * (prev_.dtheta.cross(dv) + prev_.dv.cross(alpha));
  }
  Eigen::Matrix3d Jl, G2;
  so3::LeftJacobianAndGamma2(alpha, &Jl, &G2);
  const Eigen::Vector3d dv_b = Jl * dv + scul;  // in b(k-1)
  const Eigen::Vector3d dp_b = T * (G2 * dv);   // in b(k-1)

  const Eigen::Matrix3d C0 = state_.q_nb.toRotationMatrix();
  const Eigen::Vector3d v0 = state_.v_n;
  const Eigen::Vector3d pos0 = state_.pos_llh_or_ned;
  const bool flat = earth_.flat();

  // Slow terms (gravity, Earth and transport rates, Coriolis) at mid-interval, from position and
  // velocity extrapolated half a step with the previous step's velocity change.
  const Eigen::Vector3d v_mid =
      have_prev_ ? Eigen::Vector3d(v0 + 0.5 * (T / T_prev) * prev_dv_n_total_) : v0;
  Eigen::Vector3d pos_mid = pos0;
  earth::RadiiT<double> r0{0.0, 0.0};
  if (flat) {
    pos_mid += 0.5 * T * v_mid;
  } else {
    r0 = earth::Radii(pos0(0));
    pos_mid(0) += 0.5 * T * v_mid(0) / (r0.meridian + pos0(2));
    pos_mid(1) += 0.5 * T * v_mid(1) / ((r0.prime_vertical + pos0(2)) * std::cos(pos0(0)));
    pos_mid(2) -= 0.5 * T * v_mid(2);
  }
  const Eigen::Vector3d g_n = flat ? earth_.Gravity(pos_mid) : gravity_.At(pos_mid(0), pos_mid(2));
  Eigen::Vector3d acc_slow = g_n;
  Eigen::Matrix3d C_half = Eigen::Matrix3d::Identity();     // Exp(-zeta/2): n(k-1/2) from n(k-1)
  Eigen::Quaterniond q_n = Eigen::Quaterniond::Identity();  // Exp(-zeta): n(k) from n(k-1)
  if (!flat) {
    const Eigen::Vector3d w_ie = earth_.EarthRate(pos_mid);
    const Eigen::Vector3d w_en = earth_.TransportRate(pos_mid, v_mid);
    const Eigen::Vector3d zeta = (w_ie + w_en) * T;
    acc_slow -= (2.0 * w_ie + w_en).cross(v_mid);
    C_half = so3::Exp(Eigen::Vector3d(-0.5 * zeta));
    q_n = so3::ExpQuat(Eigen::Vector3d(-zeta));
  }

  // Velocity.
  const Eigen::Matrix3d C_nb_half = C_half * C0;
  last_dv_n_ = C_nb_half * dv_b;
  Eigen::Vector3d v1 = v0 + last_dv_n_ + acc_slow * T;

  // Position: exact double integral of the specific force, trapezoid-consistent slow terms.
  const Eigen::Vector3d dp_n = v0 * T + C_nb_half * dp_b + 0.5 * T * T * acc_slow;
  Eigen::Vector3d pos1;
  if (flat) {
    pos1 = pos0 + dp_n;
  } else {
    // Curvilinear update with the radii at the mid point of this displacement.
    const double lat_mid = pos0(0) + 0.5 * dp_n(0) / (r0.meridian + pos0(2));
    const double h_mid = pos0(2) - 0.5 * dp_n(2);
    const earth::RadiiT<double> rm = earth::Radii(lat_mid);
    pos1(0) = pos0(0) + dp_n(0) / (rm.meridian + h_mid);
    pos1(1) = pos0(1) + dp_n(1) / ((rm.prime_vertical + h_mid) * std::cos(lat_mid));
    pos1(2) = pos0(2) - dp_n(2);
    if (pos1(1) > M_PI) pos1(1) -= 2.0 * M_PI;
    if (pos1(1) <= -M_PI) pos1(1) += 2.0 * M_PI;
  }
  if (options_.vertical == VerticalChannel::kHold) {
    pos1(2) = held_height_;
    v1(2) = 0.0;
  }

  // Attitude: body rotation (with coning) on the right, navigation-frame rotation on the left.
  state_.q_nb = (q_n * state_.q_nb * so3::ExpQuat(Eigen::Vector3d(alpha + beta))).normalized();
  state_.v_n = v1;
  state_.pos_llh_or_ned = pos1;
  state_.t += inc.dt;

  prev_dv_n_total_ = v1 - v0;
  prev_ = inc;
  have_prev_ = true;
}

}  // namespace seanav
