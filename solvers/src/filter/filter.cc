// ErrorStateFilter: propagation, the covariance over sub-intervals, the generic update and the
// closed-loop injection (solvers/eskf.h). Re-acquisition is in reacquisition.cc.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "../chi_square.h"
#include "seanav/core/earth.h"
#include "seanav/core/measurement_calibration.h"
#include "seanav/core/so3.h"
#include "seanav/solvers/eskf.h"

namespace seanav {
namespace {

using Mat15 = ErrorCovariance;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

void Symmetrize(MatX* P) { *P = 0.5 * (*P + P->transpose()).eval(); }

}  // namespace

ErrorStateFilter::ErrorStateFilter(const FilterOptions& options, const EarthModelOptions& earth,
                                   const NominalState& initial, const Eigen::MatrixXd& P0,
                                   const Eigen::VectorXd& calibration_sigma)
    : opt_(options),
      layout_([&] {
        if (const std::string e = options.Validate(); !e.empty())
          throw std::invalid_argument("filter options: " + e);
        return LayoutOf(options);
      }()),
      n_(layout_.dim()),
      ins_(
          [&] {
            MechanizationOptions m = options.mechanization;
            m.earth = earth;
            return m;
          }(),
          initial.nav),
      x_(initial),
      P_(P0) {
  const ImuNoiseParams& n = opt_.noise;
  if (const std::string e = n.Validate(); !e.empty())
    throw std::invalid_argument("filter noise: " + e);
  const int nc = n_ - kErrorStateDim;
  if (P_.rows() != n_ || P_.cols() != n_)
    throw std::invalid_argument("filter: P0 is " + std::to_string(P_.rows()) + "x" +
                                std::to_string(P_.cols()) + ", the state (" + layout_.Describe() +
                                ") has " + std::to_string(n_));
  if (calibration_sigma.size() != nc)
    throw std::invalid_argument("filter: " + std::to_string(calibration_sigma.size()) +
                                " calibration prior sigmas for " + std::to_string(nc) +
                                " calibration elements");
  calibration_ = VecX::Zero(nc);
  imu_calibration_ = HasImuCalibration(layout_);
  measurement_calibration_ = HasMeasurementCalibration(layout_);
  if (imu_calibration_) acc_B_ = MatX::Zero(6, n_ - kBg);
  Phi_acc_ = MatX::Identity(n_, n_);
  D_since_reset_ = VecX::Ones(n_);
  Qc_ = MatX::Zero(n_, n_);
  Qc_gap_ = MatX::Zero(n_, n_);
  // Gauss-Markov calibration elements: x' = -x / tau + w, Qc = 2 sigma^2 / tau keeps sigma.
  calibration_decay_ = VecX::Zero(nc);
  if (nc > 0 && std::isfinite(opt_.calibration_tau)) {
    calibration_decay_.setConstant(1.0 / opt_.calibration_tau);
    for (int i = 0; i < nc; ++i)
      Qc_(kErrorStateDim + i, kErrorStateDim + i) =
          2.0 * calibration_sigma(i) * calibration_sigma(i) / opt_.calibration_tau;
  }
  Qc_.block<3, 3>(kVel, kVel).diagonal().setConstant(n.accel_noise * n.accel_noise);
  Qc_.block<3, 3>(kAtt, kAtt).diagonal().setConstant(n.gyro_noise * n.gyro_noise);
  Qc_.block<3, 3>(kBg, kBg).diagonal().setConstant(n.gyro_bias_rw * n.gyro_bias_rw);
  Qc_.block<3, 3>(kBa, kBa).diagonal().setConstant(n.accel_bias_rw * n.accel_bias_rw);
  // What is estimated is no longer honest noise.
  opt_.unmodelled = WithoutEstimated(opt_.unmodelled, layout_);
  unmodelled_ = opt_.unmodelled_noise && !opt_.unmodelled.IsZero();
  if (unmodelled_) {
    const ImuUnmodelledErrors& u = opt_.unmodelled;
    const double T = opt_.bias_instability_time;
    Qc_.block<3, 3>(kBg, kBg).diagonal().array() +=
        u.gyro_bias_instability * u.gyro_bias_instability / T;
    Qc_.block<3, 3>(kBa, kBa).diagonal().array() +=
        u.accel_bias_instability * u.accel_bias_instability / T;
  }
}

Matrix15d ErrorStateFilter::UnmodelledNoise(const Eigen::Vector3d& w, const Eigen::Vector3d& f,
                                            const Eigen::Matrix3d& C_nb) const {
  // The kinematic part of the specific force, a = f + C_bn g_n: gravity's own part is constant
  // while the vessel is level and goes into the bias prior (UnmodelledBiasPrior).
  const Eigen::Vector3d a = f + C_nb.transpose() * earth().Gravity(x_.nav.pos_llh_or_ned);
  Eigen::Vector3d qg, qa;
  UnmodelledImuNoise(opt_.unmodelled, w, a, opt_.unmodelled_correlation_time, &qg, &qa);
  Matrix15d Q = Matrix15d::Zero();
  // The errors are per body axis; they enter the n-frame error states through C_nb.
  Q.block<3, 3>(kAtt, kAtt) = C_nb * qg.asDiagonal() * C_nb.transpose();
  Q.block<3, 3>(kVel, kVel) = C_nb * qa.asDiagonal() * C_nb.transpose();
  return Q;
}

double ErrorStateFilter::Gate(int dof) {
  if (opt_.gate_probability <= 0.0) return 0.0;
  if (static_cast<int>(gates_.size()) <= dof) gates_.resize(static_cast<std::size_t>(dof) + 1, 0.0);
  double& g = gates_[static_cast<std::size_t>(dof)];
  if (g == 0.0) g = internal::ChiSquareQuantile(dof, opt_.gate_probability);
  return g;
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

void ErrorStateFilter::Propagate(const ImuIncrement& inc, double row_dt) {
  ImuIncrement c = inc;
  const double dt = NsToSeconds(inc.dt);
  if (acc_T_ == 0.0) C_start_ = x_.nav.q_nb.toRotationMatrix();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  if (imu_calibration_) {
    ImuBias b;
    b.gyro = x_.b_g;
    b.accel = x_.b_a;
    CorrectImuIncrement(cal_, b, dt, inc.dtheta, inc.dv, &c.dtheta, &c.dv);
    J = ImuCorrectionJacobian(layout_, cal_, dt, inc.dtheta, inc.dv, c.dtheta, c.dv);
    // The updates map their bias columns with the row BEFORE the last one: the last row's
    // rate is in the lever-arm prediction, and its noise in H too would correlate with y's.
    prev_rate_jacobian_ =
        last_rate_jacobian_.size() ? last_rate_jacobian_ : J.rightCols(n_ - kBg) / dt;
    last_rate_jacobian_ = J.rightCols(n_ - kBg) / dt;
  } else {
    c.dtheta -= x_.b_g * dt;
    c.dv -= x_.b_a * dt;
  }
  const Eigen::Matrix3d C_before =
      imu_calibration_ ? x_.nav.q_nb.toRotationMatrix() : Eigen::Matrix3d::Identity();
  ins_.Step(c);
  x_.nav = ins_.state();
  if (imu_calibration_) {
    // The row's errors enter phi_n and dv_n through C_nb at the row's middle (the mean of its
    // ends, to second order).
    const Eigen::Matrix3d C_mid = 0.5 * (C_before + x_.nav.q_nb.toRotationMatrix());
    const int m = n_ - kBg;
    acc_B_.topRows<3>().noalias() += C_mid * J.topRightCorner(3, m);
    acc_B_.bottomRows<3>().noalias() += C_mid * J.bottomRightCorner(3, m);
  }
  last_w_ib_b_ = c.dtheta / dt;
  last_f_b_ = c.dv / dt;
  last_dt_ = row_dt > 0.0 ? row_dt : dt;
  last_bias_.gyro = x_.b_g;
  last_bias_.accel = x_.b_a;
  if (measurement_calibration_) {
    rate_rows_.push_back({c.dtheta, c.dv, dt});
    rate_dtheta_ += c.dtheta;
    rate_dv_ += c.dv;
    rate_dt_ += dt;
    // The last row and the kFilterRateSpan of rows before it.
    while (rate_rows_.size() > 2 &&
           rate_dt_ - rate_rows_.front().dt - rate_rows_.back().dt >= kFilterRateSpan - 1e-9) {
      rate_dtheta_ -= rate_rows_.front().dtheta;
      rate_dv_ -= rate_rows_.front().dv;
      rate_dt_ -= rate_rows_.front().dt;
      rate_rows_.pop_front();
    }
  }
  acc_T_ += dt;
  acc_dv_n_ += ins_.last_dv_n();
  if (unmodelled_) {
    acc_dtheta_b_ += c.dtheta;
    acc_dv_b_ += c.dv;
  }
  if (acc_T_ >= opt_.covariance_interval - 1e-12) FlushCovariance();
}

void ErrorStateFilter::FlushCovariance() {
  if (acc_T_ <= 0.0) return;
  const double T = acc_T_;
  // The biases enter through C_nb, which turns during the sub-interval: use its mean (to second
  // order the average of the ends); the specific force is the sub-interval's mean.
  const Eigen::Matrix3d C_mean = 0.5 * (C_start_ + x_.nav.q_nb.toRotationMatrix());
  MatX F = MatX::Zero(n_, n_);
  F.topLeftCorner<15, 15>() = ErrorDynamics(acc_dv_n_ / T, C_mean);
  if (imu_calibration_) {
    // The bias and calibration columns of the attitude and velocity rows, from the correction's
    // Jacobian at each row (acc_B_) in place of -C_mean.
    const int m = n_ - kBg;
    F.block(kAtt, kBg, 3, m) = acc_B_.topRows<3>() / T;
    F.block(kVel, kBg, 3, m) = acc_B_.bottomRows<3>() / T;
    acc_B_.setZero();
  }
  for (int i = 0; i < calibration_decay_.size(); ++i)
    F(kErrorStateDim + i, kErrorStateDim + i) = -calibration_decay_(i);
  const MatX FT = F * T;
  MatX Phi = MatX::Identity(n_, n_) + FT;
  MatX Qc_unmodelled;
  if (unmodelled_) {
    Qc_unmodelled = Qc_;
    Qc_unmodelled.topLeftCorner<15, 15>() +=
        UnmodelledNoise(acc_dtheta_b_ / T, acc_dv_b_ / T, C_mean);
    acc_dtheta_b_.setZero();
    acc_dv_b_.setZero();
  }
  MatX Qc_sum;
  const MatX* Qc_ptr = unmodelled_ ? &Qc_unmodelled : &Qc_;
  if (!Qc_gap_.isZero()) {
    Qc_sum = *Qc_ptr + Qc_gap_;
    Qc_ptr = &Qc_sum;
  }
  const MatX& Qc = *Qc_ptr;
  MatX Qd;
  if (opt_.second_order) {
    Phi.noalias() += 0.5 * FT * FT;
    const MatX FQ = F * Qc;
    Qd = Qc * T + (FQ + FQ.transpose()) * (0.5 * T * T) + FQ * F.transpose() * (T * T * T / 3.0);
  } else {
    Qd = Qc * T;
  }
  P_ = Phi * P_ * Phi.transpose() + Qd;
  Symmetrize(&P_);
  if (opt_.record_for_smoother) Phi_acc_ = Phi * Phi_acc_;
  acc_T_ = 0.0;
  acc_dv_n_.setZero();
}

void ErrorStateFilter::SetGapNoise(double gyro_q, double accel_q) {
  FlushCovariance();
  Qc_gap_.setZero(n_, n_);
  Qc_gap_.block<3, 3>(kAtt, kAtt).diagonal().setConstant(gyro_q);
  Qc_gap_.block<3, 3>(kVel, kVel).diagonal().setConstant(accel_q);
  ins_.ResetHistory();
}

MeasurementContext ErrorStateFilter::Context() const {
  MeasurementContext c =
      MakeContext(earth(), ToImuState(earth(), x_), last_w_ib_b_, last_f_b_, last_bias_);
  SetInputNoise(opt_.noise.gyro_noise, opt_.noise.accel_noise, last_dt_, &c);
  return c;
}

Innovation ErrorStateFilter::Update(const MeasurementModel& model, const Measurement& m,
                                    const Eigen::MatrixXd* R_gain, bool may_reacquire,
                                    bool on_sensor_clock) {
  if (m.t != x_.nav.t)
    throw std::invalid_argument("filter: a " + model.kind() +
                                " measurement at t = " + FormatTime(m.t) +
                                " s given at the filter's t = " + FormatTime(x_.nav.t) + " s");
  const int dim = model.dim();
  if (m.z.size() != dim || m.R.rows() != dim || m.R.cols() != dim)
    throw std::invalid_argument("filter: a " + model.kind() +
                                " measurement at t = " + FormatTime(m.t) + " s has z of size " +
                                std::to_string(m.z.size()) + " and R of " +
                                std::to_string(m.R.rows()) + "x" + std::to_string(m.R.cols()) +
                                ", the kind has " + std::to_string(dim));
  if (R_gain && (R_gain->rows() != dim || R_gain->cols() != dim))
    throw std::invalid_argument("filter: a " + model.kind() + " measurement's R_gain is not " +
                                std::to_string(dim) + "x" + std::to_string(dim));
  FlushCovariance();
  Innovation in;
  in.t = x_.nav.t;
  in.kind = model.kind();
  Eigen::MatrixXd H15, H_meas;
  Eigen::VectorXd y;
  if (measurement_calibration_) {
    // The lever arm's and the time offset's columns (core/measurement_calibration.h), with the
    // navigation columns from the tangent Jacobian mapped to the filter's error: the kinds' own
    // analytic filter Jacobians know neither block.
    Eigen::MatrixXd H_tangent;
    // The mean over the rows before the last (whose rates are in the prediction: independent
    // noise), or the last row's alone at the start.
    RateMean mean;
    if (rate_rows_.size() > 1) {
      const RateRow& last = rate_rows_.back();
      const double T = rate_dt_ - last.dt;
      mean.w_ib_b = (rate_dtheta_ - last.dtheta) / T;
      mean.f_b = (rate_dv_ - last.dv) / T;
    } else {
      mean.w_ib_b = last_w_ib_b_;
      mean.f_b = last_f_b_;
    }
    mean.bias_removed = last_bias_;
    y = CalibratedInnovation(model, earth(), ToImuState(earth(), x_), Context(), m.z, layout_,
                             calibration_, on_sensor_clock, &H_tangent, &mean);
    H15 = H_tangent.leftCols<15>() * TangentFromFilterJacobian(earth(), x_);
    H_meas = H_tangent.rightCols(n_ - kErrorStateDim);
  } else {
    y = model.FilterInnovation(earth(), x_, Context(), m.z, &H15);
  }
  // The models see the 15 navigation and bias elements; their bias columns are their
  // dependence on the context's corrected rates (w = w_meas - b_g, f = f_meas - b_a: the rates'
  // Jacobians are -I). With IMU calibration the rates depend on the terms as the correction's
  // Jacobian says (last_rate_jacobian_), so those columns become H_w dw/dx + H_f df/dx with
  // H_w = -H_bg, H_f = -H_ba: a lever-arm velocity sees a gyro g-sensitivity as it sees the
  // gyro bias (without it the two, indistinguishable while f is constant, were told apart by
  // the velocity fixes alone: 5 sigma errors in S_xz on a simulated voyage).
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, n_);
  H.leftCols<15>() = H15;
  if (imu_calibration_ && prev_rate_jacobian_.size() > 0) {
    const Eigen::MatrixXd H_w = -H15.middleCols<3>(kBg), H_f = -H15.middleCols<3>(kBa);
    H.rightCols(n_ - kBg) =
        H_w * prev_rate_jacobian_.topRows<3>() + H_f * prev_rate_jacobian_.bottomRows<3>();
  }
  if (measurement_calibration_) H.rightCols(n_ - kErrorStateDim) += H_meas;
  // The noise the context's rates bring into the prediction (a lever-arm velocity's gyro
  // noise; InputNoiseCovariance), in the gate, the gain and the covariance alike.
  const Eigen::MatrixXd R_in = InputNoiseCovariance(model, ToImuState(earth(), x_), Context(), m.z);
  const Eigen::MatrixXd R = m.R + R_in;
  Eigen::MatrixXd R_gain_in;
  if (R_gain) R_gain_in = *R_gain + R_in;
  const Eigen::MatrixXd* R_gain_used = R_gain ? &R_gain_in : nullptr;
  Apply(y, H, R, R_gain_used, true, &in);
  if (opt_.reacquire_after > 0 && may_reacquire) {
    if (in.rejected) {
      if (runs_[in.kind].empty()) run_start_[in.kind] = in.t;
      Reacquire(y, H, R, R_gain_used, &in);
    } else {
      runs_[in.kind].clear();  // an accepted measurement ends the kind's run
    }
  }
  if (!in.rejected) last_accepted_[in.kind] = in.t;
  return in;
}

void ErrorStateFilter::Apply(const Eigen::VectorXd& y, const Eigen::MatrixXd& H,
                             const Eigen::MatrixXd& R, const Eigen::MatrixXd* R_gain, bool gate,
                             Innovation* in) {
  // Fixed sizes for the usual dimensions: the same arithmetic (and the same bits) as a
  // hand-written update of that size.
  switch (y.size()) {
    case 1:
      UpdateWith<1>(y, H, R, R_gain, gate, in);
      break;
    case 2:
      UpdateWith<2>(y, H, R, R_gain, gate, in);
      break;
    case 3:
      UpdateWith<3>(y, H, R, R_gain, gate, in);
      break;
    case 4:
      UpdateWith<4>(y, H, R, R_gain, gate, in);
      break;
    case 5:
      UpdateWith<5>(y, H, R, R_gain, gate, in);
      break;
    case 6:
      UpdateWith<6>(y, H, R, R_gain, gate, in);
      break;
    default:
      UpdateWith<Eigen::Dynamic>(y, H, R, R_gain, gate, in);
      break;
  }
}

template <int M>
void ErrorStateFilter::UpdateWith(const Eigen::VectorXd& y_in, const Eigen::MatrixXd& H_in,
                                  const Eigen::MatrixXd& R_in, const Eigen::MatrixXd* R_gain_in,
                                  bool gate_it, Innovation* in) {
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatM = Eigen::Matrix<double, M, M>;
  using MatMxN = Eigen::Matrix<double, M, Eigen::Dynamic>;
  using MatNxM = Eigen::Matrix<double, Eigen::Dynamic, M>;
  const VecM y = y_in;
  const MatMxN H = H_in;
  const MatM R = R_in;
  const MatNxM PHt = P_ * H.transpose();
  const MatM S = H * PHt + R;
  // Element by element: GCC 12 warns (-Warray-bounds, a false positive) on Eigen's vectorized
  // copy of a 1x1 fixed matrix into a dynamic one.
  in->y.resize(y.size());
  in->S.resize(S.rows(), S.cols());
  for (Eigen::Index i = 0; i < S.rows(); ++i) {
    in->y(i) = y(i);
    for (Eigen::Index j = 0; j < S.cols(); ++j) in->S(i, j) = S(i, j);
  }
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("filter: the " + in->kind + " innovation covariance at t = " +
                                FormatTime(in->t) + " s is not positive definite (check R)");
  in->nis = y.dot(llt.solve(y));
  const double gate = gate_it ? Gate(static_cast<int>(y.size())) : 0.0;
  if (gate > 0.0 && in->nis > gate) {
    in->rejected = true;
    return;
  }
  // K = P H^T (H P H^T + R)^-1, with R_gain for R if given (the gate above kept R).
  MatNxM K;
  MatM Rg = R;
  if (R_gain_in) {
    Rg = *R_gain_in;
    const Eigen::LLT<MatM> llt_gain(MatM(H * PHt + Rg));
    if (llt_gain.info() != Eigen::Success)
      throw std::invalid_argument("filter: the " + in->kind + " gain covariance at t = " +
                                  FormatTime(in->t) + " s is not positive definite");
    K = llt_gain.solve(PHt.transpose()).transpose();
  } else {
    K = llt.solve(PHt.transpose()).transpose();
  }
  if (hold_heading_) K.row(kAtt + 2).setZero();  // a consider state (Schmidt): Joseph below
  const VecX dx = K * y;
  if (opt_.joseph || hold_heading_) {
    // P = (I - K H) P (I - K H)^T + K R K^T: stays symmetric positive semi-definite.
    const MatX IKH = MatX::Identity(n_, n_) - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * Rg * K.transpose();
  } else {
    P_ = (MatX::Identity(n_, n_) - K * H) * P_;
  }
  Symmetrize(&P_);
  Inject(dx);
}

void ErrorStateFilter::SetCalibration(const VecX& calibration) {
  if (calibration.size() != calibration_.size())
    throw std::invalid_argument("filter: " + std::to_string(calibration.size()) +
                                " calibration estimates for a state with " +
                                std::to_string(calibration_.size()) + " (" + layout_.Describe() +
                                ")");
  calibration_ = calibration;
  if (imu_calibration_) cal_ = ImuCalibrationFrom(layout_, calibration_);
}

void ErrorStateFilter::Inject(const VecX& dx) {
  x_ = Retract(earth(), x_, dx.head<15>());
  if (n_ > kErrorStateDim) {
    calibration_ += dx.tail(n_ - kErrorStateDim);
    if (imu_calibration_) cal_ = ImuCalibrationFrom(layout_, calibration_);
  }
  // Reset: after the injection C_est' = Exp(dphi) C_est, the error about the new estimate is
  // phi' = Log(Exp(phi) Exp(-dphi)) = phi - dphi + [dphi/2]x phi + ... (BCH), so the attitude
  // block of the reset Jacobian is G = I + [dphi/2]x. Sola 2017 ("Quaternion kinematics for the
  // error-state Kalman filter", Sec. 7.2) derives I - [dtheta/2]x for the local (right-side)
  // error; ours sits on the left (docs/conventions.md), hence the plus sign.
  MatX G = MatX::Identity(n_, n_);
  G.block<3, 3>(kAtt, kAtt) += 0.5 * so3::Hat(Eigen::Vector3d(dx.segment<3>(kAtt)));
  P_ = G * P_ * G.transpose();
  ins_.SetState(x_.nav);
}

}  // namespace seanav
