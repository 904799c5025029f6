#include "seanav/solvers/eskf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "chi_square.h"
#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/so3.h"

namespace seanav {
namespace {

using Mat15 = ErrorCovariance;
using Vec15 = Eigen::Matrix<double, 15, 1>;

void Symmetrize(Mat15* P) { *P = 0.5 * (*P + P->transpose()).eval(); }

// Re-acquisition scales the covariance: P -> D P D with D = sqrt(s) on position and velocity,
// sqrt(min(s, attitude_cap)) on the attitude, and 1 on the biases. This is D's diagonal.
Vec15 NavigationScale(double s, double attitude_cap) {
  Vec15 d = Vec15::Ones();
  d.head<6>().setConstant(std::sqrt(s));
  d.segment<3>(kAtt).setConstant(std::sqrt(std::min(s, attitude_cap)));
  return d;
}

}  // namespace

std::string FilterOptions::Validate() const {
  if (const std::string e = mechanization.Validate(); !e.empty()) return e;
  if (!noise_from_dataset)
    if (const std::string e = noise.Validate(); !e.empty()) return e;
  if (!(covariance_interval >= 0.0) || covariance_interval > 1.0)
    return "covariance_interval must be in [0, 1] s";
  if (const std::string e = imu_gap.Validate(); !e.empty()) return e;
  if (!(gate_probability >= 0.0) || !(gate_probability < 1.0))
    return "gate_probability must be in [0, 1)";
  if (reacquire_after != 0 && (reacquire_after < 3 || reacquire_after > 100))
    return "reacquire_after must be 0 (never) or in [3, 100] (a run of 2 has nothing to test)";
  if (!(reacquire_span > 0.0) || !std::isfinite(reacquire_span))
    return "reacquire_span must be > 0 s";
  if (!(reacquire_probability > 0.0) || !(reacquire_probability < 1.0))
    return "reacquire_probability must be in (0, 1)";
  if (!(reacquire_gap > 0.0) || !std::isfinite(reacquire_gap)) return "reacquire_gap must be > 0 s";
  if (!(reacquire_attitude_sigma > 0.0) || !std::isfinite(reacquire_attitude_sigma))
    return "reacquire_attitude_sigma must be > 0 rad";
  if (!(reacquire_lockout >= 0.0) || !std::isfinite(reacquire_lockout))
    return "reacquire_lockout must be >= 0 s";
  if (!(unmodelled_correlation_time > 0.0) || !std::isfinite(unmodelled_correlation_time))
    return "unmodelled_correlation_time must be > 0 s";
  if (!(bias_instability_time > 0.0) || !std::isfinite(bias_instability_time))
    return "bias_instability_time must be > 0 s";
  if (const std::string e = unmodelled.Validate(); !e.empty()) return "unmodelled errors: " + e;
  if (const std::string e = aiding.Validate(); !e.empty()) return e;
  if (record_for_smoother && !updates) return "record_for_smoother needs updates";
  if (!(key_interval > 0.0) || key_interval > 60.0) return "key_interval must be in (0, 60] s";
  return {};
}

void BindFilterOptions(FilterOptions* o, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Custom(
      {"vertical_channel", "free|hold", "", "",
       "free: integrate height and down velocity; hold: keep the height (a ship at sea)", ""},
      [o](const std::string& v) {
        if (v == "free") {
          o->mechanization.vertical = VerticalChannel::kFree;
        } else if (v == "hold") {
          o->mechanization.vertical = VerticalChannel::kHold;
        } else {
          throw std::invalid_argument(
              "option 'vertical_channel': expected one of free|hold, "
              "got '" +
              v + "'");
        }
      },
      [o] {
        return std::string(o->mechanization.vertical == VerticalChannel::kFree ? "free" : "hold");
      });
  t->Bool("coning_correction", &o->mechanization.coning_correction,
          "two-sample coning correction of the attitude update");
  t->Bool("sculling_correction", &o->mechanization.sculling_correction,
          "two-sample sculling correction of the velocity update");
  t->Custom(
      {"max_imu_interval", "number", "s", "(0, 10]",
       "longest IMU row interval accepted (a longer gap is an error)", ""},
      [o](const std::string& v) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (v.empty() || end != v.c_str() + v.size() || !(x > 0.0) || !(x <= 10.0))
          throw std::invalid_argument(
              "option 'max_imu_interval': expected a number in (0, 10] (s), got '" + v + "'");
        o->mechanization.max_interval = SecondsToNs(x);
      },
      [o] { return OptionNumberText(NsToSeconds(o->mechanization.max_interval)); });
  BindImuGap(&o->imu_gap, t);
  t->Bool("force_flat_earth", &o->force_flat_earth,
          "process in flat-Earth NED at the data set's origin whatever the data set says");
  t->Bool("noise_from_dataset", &o->noise_from_dataset,
          "take the IMU noise densities from dataset.yaml (else from the four options below)");
  t->Number("gyro_noise", &o->noise.gyro_noise, "rad/s/sqrt(Hz)",
            "gyro white noise density (used when noise_from_dataset is false)", 0.0, inf);
  t->Number("accel_noise", &o->noise.accel_noise, "m/s^2/sqrt(Hz)",
            "accelerometer white noise density (noise_from_dataset false)", 0.0, inf);
  t->Number("gyro_bias_rw", &o->noise.gyro_bias_rw, "rad/s^2/sqrt(Hz)",
            "gyro bias random-walk density (noise_from_dataset false)", 0.0, inf);
  t->Number("accel_bias_rw", &o->noise.accel_bias_rw, "m/s^3/sqrt(Hz)",
            "accelerometer bias random-walk density (noise_from_dataset false)", 0.0, inf);
  t->Number("covariance_interval", &o->covariance_interval, "s",
            "longest covariance sub-interval; 0 propagates the covariance at every IMU row", 0.0,
            1.0);
  t->Bool("second_order", &o->second_order,
          "Phi = I + F T + (F T)^2/2 and the second-order Van Loan Q (false: I + F T, Qc T)");
  t->Bool("use_position", &o->use_position, "GNSS position updates");
  t->Bool("use_velocity", &o->use_velocity, "GNSS velocity updates (when the data set has them)");
  t->Bool("use_lever_arm", &o->use_lever_arm,
          "the antenna at its lever arm (false: at the IMU, as the paper)");
  BindAidingOptions(&o->aiding, t);
  t->Bool("hold_heading_at_rest", &o->hold_heading_at_rest,
          "updates inside a rest window leave the heading untouched (it is unobservable there)");
  t->Bool("joseph", &o->joseph,
          "Joseph-form covariance update (false: P = (I - K H) P, as the paper)");
  t->Number("gate_probability", &o->gate_probability, "",
            "chi-square innovation gate probability per update (with its dof); 0 = no gate", 0.0,
            1.0, false, true);
  t->Integer("reacquire_after", &o->reacquire_after,
             "re-acquire after this many consecutive rejected measurements of a kind that agree "
             "among themselves (0 = never, else >= 3)",
             0, 100);
  t->Number("reacquire_span", &o->reacquire_span, "s",
            "longest time from the first to the last measurement of a re-acquisition run", 0.0, inf,
            true);
  t->Number("reacquire_probability", &o->reacquire_probability, "",
            "chi-square probability of the run's consistency test", 0.0, 1.0, true, true);
  t->Number("reacquire_gap", &o->reacquire_gap, "s",
            "a run of rejections this long after the kind's last accepted measurement follows "
            "an outage and may re-acquire at once",
            0.0, inf, true);
  t->Number("reacquire_lockout", &o->reacquire_lockout, "s",
            "a run inside a continuing stream of measurements may re-acquire after this long", 0.0,
            inf);
  t->Number("reacquire_attitude_sigma", &o->reacquire_attitude_sigma, "rad",
            "a re-acquisition that only attitude can explain grows its covariance to no sigma "
            "beyond this (or its own, if larger)",
            0.0, inf, true);
  t->Bool("unmodelled_noise", &o->unmodelled_noise,
          "process noise and bias prior for the data set's imu.unmodelled errors, and GNSS "
          "weights for its gnss.correlated errors");
  BindUnmodelledTimes(&o->unmodelled_correlation_time, &o->bias_instability_time, t);
  t->Number("key_interval", &o->key_interval, "s",
            "rts: longest step between smoothed states inside a gap of the measurements", 0.0, 60.0,
            true);
  t->Bool("updates", &o->updates, "measurement updates (false: dead reckoning)");
  t->Bool("dense_output", &o->dense_output,
          "also output the nominal state at every IMU row (estimate_dense.csv)");
}

FilterOptions EskfOptions() { return FilterOptions{}; }

FilterOptions RtsFilterOptions() {
  FilterOptions o;
  o.hold_heading_at_rest = false;
  return o;
}

FilterOptions PaperEkfOptions() {
  FilterOptions o;
  o.force_flat_earth = true;       // the paper works in a flat-Earth NED frame
  o.covariance_interval = 0.0;     // P = Phi P Phi^T + Q at every IMU step
  o.second_order = false;          // Phi = I + F dt, Q = Qc dt
  o.use_velocity = false;          // GPS position updates only
  o.use_lever_arm = false;         // the paper's antenna is at the IMU
  o.joseph = false;                // P = (I - K H) P
  o.gate_probability = 0.0;        // no innovation gate
  o.reacquire_after = 0;           // nor a re-acquisition rule
  o.unmodelled_noise = false;      // the paper's process noise is white noise and random walks
  o.aiding.zero_velocity = false;  // nor stationary updates
  o.aiding.zero_angular_rate = false;
  o.hold_heading_at_rest = false;
  return o;
}

FilterOptions InsOptions() {
  FilterOptions o;
  o.updates = false;
  return o;
}

ErrorStateFilter::ErrorStateFilter(const FilterOptions& options, const EarthModelOptions& earth,
                                   const NominalState& initial, const ErrorCovariance& P0)
    : opt_(options),
      ins_(
          [&] {
            MechanizationOptions m = options.mechanization;
            m.earth = earth;
            return m;
          }(),
          initial.nav),
      x_(initial),
      P_(P0) {
  if (const std::string e = opt_.Validate(); !e.empty())
    throw std::invalid_argument("filter options: " + e);
  const ImuNoiseParams& n = opt_.noise;
  if (const std::string e = n.Validate(); !e.empty())
    throw std::invalid_argument("filter noise: " + e);
  Qc_.block<3, 3>(kVel, kVel).diagonal().setConstant(n.accel_noise * n.accel_noise);
  Qc_.block<3, 3>(kAtt, kAtt).diagonal().setConstant(n.gyro_noise * n.gyro_noise);
  Qc_.block<3, 3>(kBg, kBg).diagonal().setConstant(n.gyro_bias_rw * n.gyro_bias_rw);
  Qc_.block<3, 3>(kBa, kBa).diagonal().setConstant(n.accel_bias_rw * n.accel_bias_rw);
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

void ErrorStateFilter::Propagate(const ImuIncrement& inc) {
  ImuIncrement c = inc;
  const double dt = NsToSeconds(inc.dt);
  if (acc_T_ == 0.0) C_start_ = x_.nav.q_nb.toRotationMatrix();
  c.dtheta -= x_.b_g * dt;
  c.dv -= x_.b_a * dt;
  ins_.Step(c);
  x_.nav = ins_.state();
  last_w_ib_b_ = c.dtheta / dt;
  last_f_b_ = c.dv / dt;
  last_bias_.gyro = x_.b_g;
  last_bias_.accel = x_.b_a;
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
  const Mat15 F = ErrorDynamics(acc_dv_n_ / T, C_mean);
  const Mat15 FT = F * T;
  Mat15 Phi = Mat15::Identity() + FT;
  Mat15 Qc_unmodelled;
  if (unmodelled_) {
    Qc_unmodelled = Qc_ + UnmodelledNoise(acc_dtheta_b_ / T, acc_dv_b_ / T, C_mean);
    acc_dtheta_b_.setZero();
    acc_dv_b_.setZero();
  }
  Mat15 Qc_sum;
  const Mat15* Qc_ptr = unmodelled_ ? &Qc_unmodelled : &Qc_;
  if (!Qc_gap_.isZero()) {
    Qc_sum = *Qc_ptr + Qc_gap_;
    Qc_ptr = &Qc_sum;
  }
  const Mat15& Qc = *Qc_ptr;
  Mat15 Qd;
  if (opt_.second_order) {
    Phi.noalias() += 0.5 * FT * FT;
    const Mat15 FQ = F * Qc;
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
  Qc_gap_.setZero();
  Qc_gap_.block<3, 3>(kAtt, kAtt).diagonal().setConstant(gyro_q);
  Qc_gap_.block<3, 3>(kVel, kVel).diagonal().setConstant(accel_q);
  ins_.ResetHistory();
}

MeasurementContext ErrorStateFilter::Context() const {
  return MakeContext(earth(), ToImuState(earth(), x_), last_w_ib_b_, last_f_b_, last_bias_);
}

Innovation ErrorStateFilter::Update(const MeasurementModel& model, const Measurement& m,
                                    const Eigen::MatrixXd* R_gain, bool may_reacquire) {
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
  Eigen::MatrixXd H;
  const Eigen::VectorXd y = model.FilterInnovation(earth(), x_, Context(), m.z, &H);
  Apply(y, H, m.R, R_gain, true, &in);
  if (opt_.reacquire_after > 0 && may_reacquire) {
    if (in.rejected) {
      if (runs_[in.kind].empty()) run_start_[in.kind] = in.t;
      Reacquire(y, H, m.R, R_gain, &in);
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

namespace {

// The run's consistency statistic: the weighted least-squares fit of a straight line in time,
// y_k = a + b (t_k - t_last), to the run's innovations with weights R_k^-1, and its minimum
// sum of squares (chi-square with dim (n - 2) dof if the innovations differ by the
// measurements' own noise alone). The INS error changes the innovations smoothly (by its
// velocity error and, over a few seconds, negligibly by its acceleration error); an outlier
// does not fit.
template <typename Run>
double LineFitChiSquare(const Run& run) {
  const Eigen::Index m = run.back().y.size();
  const Eigen::Index n = static_cast<Eigen::Index>(run.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n * m, 2 * m);
  Eigen::VectorXd b(n * m);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& e = run[static_cast<std::size_t>(k)];
    const double tau = NsToSeconds(e.t - run.back().t);
    // Whiten by L^-1 (R = L L^T).
    const Eigen::LLT<Eigen::MatrixXd> llt(e.R);
    Eigen::MatrixXd block(m, 2 * m);
    block << Eigen::MatrixXd::Identity(m, m), tau * Eigen::MatrixXd::Identity(m, m);
    A.middleRows(k * m, m) = llt.matrixL().solve(block);
    b.segment(k * m, m) = llt.matrixL().solve(e.y);
  }
  const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(b);
  return (A * theta - b).squaredNorm();
}

}  // namespace

void ErrorStateFilter::Reacquire(const Eigen::VectorXd& y, const Eigen::MatrixXd& H,
                                 const Eigen::MatrixXd& R, const Eigen::MatrixXd* R_gain,
                                 Innovation* in) {
  std::vector<Rejected>& run = runs_[in->kind];
  run.push_back({in->t, y, R});
  // Keep the newest reacquire_after rejections within reacquire_span.
  const TimeNs span = SecondsToNs(opt_.reacquire_span);
  while (!run.empty() && (run.front().t < in->t - span ||
                          run.size() > static_cast<std::size_t>(opt_.reacquire_after)))
    run.erase(run.begin());
  if (run.size() < static_cast<std::size_t>(opt_.reacquire_after)) return;
  const int dim = static_cast<int>(y.size());
  const int dof = dim * (opt_.reacquire_after - 2);
  const double stat = LineFitChiSquare(run);
  const double limit = dof > 0 ? internal::ChiSquareQuantile(dof, opt_.reacquire_probability) : 0.0;
  if (dof > 0 && !(stat <= limit)) return;  // the run disagrees with itself: an outlier in it
  // A lockout follows an outage: the run began at least reacquire_gap after the kind's last
  // accepted measurement (or there was none). Inside a continuing stream the rejections are the
  // model's mismatch, and the run must last reacquire_lockout before it may re-acquire.
  const auto la = last_accepted_.find(in->kind);
  const TimeNs first = run_start_[in->kind];
  const bool after_outage =
      la == last_accepted_.end() || first - la->second >= SecondsToNs(opt_.reacquire_gap);
  if (!after_outage && in->t - first < SecondsToNs(opt_.reacquire_lockout)) return;
  // The scale s of the navigation covariance (P -> D P D, NavigationScale: sqrt(s) on position
  // and velocity, 1 on the biases) at which the newest innovation is typical:
  // y^T (H D P D H^T + R)^-1 y = dim. NIS falls as s grows; bisection on log s. The attitude is
  // not scaled: the drift of an INS in an outage shows in its position and velocity first, and
  // an attitude covariance grown with them lets one fix drag the heading (on harbour, a 40 m
  // lockout after a 30 s outage moved the heading 3.4 deg with the attitude scaled up to a 5 deg
  // sigma, 0.25 deg without). Only where no growth of position and velocity explains the
  // innovation (a kind that sees the attitude alone) does the attitude grow, to no sigma beyond
  // reacquire_attitude_sigma (or its own, if larger).
  const double max_att_var = P_.block<3, 3>(kAtt, kAtt).diagonal().maxCoeff();
  const double att_sigma = opt_.reacquire_attitude_sigma;
  const double attitude_only_cap =
      max_att_var > 0.0 ? std::max(1.0, att_sigma * att_sigma / max_att_var) : 1.0;
  double attitude_cap = 1.0;
  auto nis_at = [&](double scale) {
    const Eigen::MatrixXd HD = H * NavigationScale(scale, attitude_cap).asDiagonal();
    const Eigen::MatrixXd S = HD * P_ * HD.transpose() + R;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    return y.dot(llt.solve(y));
  };
  const double kMaxScale = 1e12;
  if (nis_at(kMaxScale) > dim) attitude_cap = attitude_only_cap;
  if (nis_at(kMaxScale) > dim) {
    log_.push_back("t = " + FormatTime(in->t) + " s: " + in->kind + ": " +
                   std::to_string(run.size()) +
                   " consecutive rejections agree among themselves, but no growth of the "
                   "navigation covariance explains them; not re-acquired");
    run.clear();
    return;
  }
  double lo = 0.0, hi = std::log(kMaxScale);  // log s
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (nis_at(std::exp(mid)) > dim ? lo : hi) = mid;
  }
  const double scale = std::exp(hi);
  const Vec15 d = NavigationScale(scale, attitude_cap);
  const double att_scale = std::min(scale, attitude_cap);
  P_ = d.asDiagonal() * P_ * d.asDiagonal();
  D_since_reset_ = d.cwiseProduct(D_since_reset_);
  scale_since_reset_ *= scale;
  const double nis_before = in->nis;
  *in = Innovation{in->t, in->kind, {}, {}, 0.0, false, scale};
  Apply(y, H, R, R_gain, false, in);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "t = %s s: %s re-acquired after %zu consecutive rejections %s (NIS %.1f; the "
                "run agrees among itself, line-fit chi-square %.2f <= %.2f with %d dof): "
                "position and velocity covariance scaled by %.3g, attitude by %.3g",
                FormatTime(in->t).c_str(), in->kind.c_str(), run.size(),
                after_outage ? "after an outage" : "in a continuing stream", nis_before, stat,
                limit, dof, scale, att_scale);
  log_.emplace_back(buf);
  run.clear();
}

template <int M>
void ErrorStateFilter::UpdateWith(const Eigen::VectorXd& y_in, const Eigen::MatrixXd& H_in,
                                  const Eigen::MatrixXd& R_in, const Eigen::MatrixXd* R_gain_in,
                                  bool gate_it, Innovation* in) {
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatM = Eigen::Matrix<double, M, M>;
  using MatMx15 = Eigen::Matrix<double, M, 15>;
  const VecM y = y_in;
  const MatMx15 H = H_in;
  const MatM R = R_in;
  const Eigen::Matrix<double, 15, M> PHt = P_ * H.transpose();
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
  Eigen::Matrix<double, 15, M> K;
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
  const Vec15 dx = K * y;
  if (opt_.joseph || hold_heading_) {
    // P = (I - K H) P (I - K H)^T + K R K^T: stays symmetric positive semi-definite.
    const Mat15 IKH = Mat15::Identity() - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * Rg * K.transpose();
  } else {
    P_ = (Mat15::Identity() - K * H) * P_;
  }
  Symmetrize(&P_);
  Inject(dx);
}

void ErrorStateFilter::Inject(const Vec15& dx) {
  x_ = Retract(earth(), x_, dx);
  // Reset: after the injection C_est' = Exp(dphi) C_est, the error about the new estimate is
  // phi' = Log(Exp(phi) Exp(-dphi)) = phi - dphi + [dphi/2]x phi + ... (BCH), so the attitude
  // block of the reset Jacobian is G = I + [dphi/2]x. Sola 2017 ("Quaternion kinematics for the
  // error-state Kalman filter", Sec. 7.2) derives I - [dtheta/2]x for the local (right-side)
  // error; ours sits on the left (docs/conventions.md), hence the plus sign.
  Mat15 G = Mat15::Identity();
  G.block<3, 3>(kAtt, kAtt) += 0.5 * so3::Hat(Eigen::Vector3d(dx.segment<3>(kAtt)));
  P_ = G * P_ * G.transpose();
  ins_.SetState(x_.nav);
}

std::vector<ScheduledMeasurement> ScheduleMeasurements(
    const Dataset& d, const FilterOptions& options, const EarthModel& earth,
    std::vector<std::unique_ptr<MeasurementModel>>* models) {
  const Eigen::Vector3d lever =
      options.use_lever_arm ? d.info.gnss.lever_arm_b : Eigen::Vector3d::Zero();
  models->clear();
  models->push_back(std::make_unique<GnssPositionModel>(lever));
  models->push_back(std::make_unique<GnssVelocityModel>(lever));
  const MeasurementModel* pos = (*models)[0].get();
  const MeasurementModel* vel = (*models)[1].get();
  std::vector<ScheduledMeasurement> out;
  const TimeNs gnss_latency = SecondsToNs(d.info.gnss.latency);
  const TimeNs velocity_latency = SecondsToNs(d.info.gnss.VelocityLatency());
  // A correlated error (gnss.correlated: Gauss-Markov, sigma s, time tau) sampled every dt
  // carries the information of a white error of variance s^2 2 tau / dt: the same spectral
  // density at low frequency (Maybeck 1979, Sec. 4.11; Brown & Hwang 2012, Sec. 2.9), which is
  // what a filter averaging over more than tau sees. The gain uses that, the gate the fix's own
  // covariance.
  const GnssSetup& gs = d.info.gnss;
  auto gain_covariance = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& sigma_c,
                             double tau) -> Eigen::MatrixXd {
    if (!options.unmodelled_noise || sigma_c.isZero()) return {};
    const double k = std::max(1.0, 2.0 * tau * gs.rate_hz);
    return R + Eigen::Matrix3d(sigma_c.cwiseAbs2().asDiagonal()) * (k - 1.0);
  };
  for (const GnssFix& fix : d.gnss) {
    const TimeNs t = fix.t - gnss_latency;        // time of validity
    const TimeNs t_v = fix.t - velocity_latency;  // the velocity's (GnssSetup::velocity_latency)
    if (options.use_position && t > d.info.initial.t) {
      const Eigen::Matrix3d R = fix.PositionCovariance();
      ScheduledMeasurement s{pos,
                             {t, GnssFixInWorld(earth, fix.pos), R},
                             gain_covariance(R, gs.correlated_sigma_pos, gs.correlated_tau_pos)};
      out.push_back(std::move(s));
    }
    if (options.use_velocity && fix.has_velocity && t_v > d.info.initial.t) {
      const Eigen::Matrix3d R = fix.VelocityCovariance();
      ScheduledMeasurement s{vel,
                             {t_v, fix.v_n, R},
                             gain_covariance(R, gs.correlated_sigma_vel, gs.correlated_tau_vel)};
      out.push_back(std::move(s));
    }
  }
  // Every further series through its registered kind's model, the aiding rows among them.
  std::vector<RestWindow> rest;
  std::vector<MeasurementSeries> series_all = d.series;
  const std::size_t own = series_all.size();  // the data set's; the aiding rows follow
  for (MeasurementSeries& s : AidingSeries(d, options.aiding, &rest))
    series_all.push_back(std::move(s));
  for (std::size_t si = 0; si < series_all.size(); ++si) {
    const MeasurementSeries& series = series_all[si];
    const MeasurementKindInfo* info = FindMeasurementKind(series.kind);
    if (!info)
      throw std::invalid_argument("the data set has " + series.kind +
                                  " measurements but no such kind is registered");
    models->push_back(info->make(series.params));
    const MeasurementModel* model = models->back().get();
    const TimeNs latency = SecondsToNs(series.latency);
    for (const Measurement& row : series.rows) {
      Measurement m = row;
      m.t = row.t - latency;
      if (m.t <= d.info.initial.t) continue;  // before the start: not used
      out.push_back({model, std::move(m), {}, false, si >= own});
    }
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const ScheduledMeasurement& a, const ScheduledMeasurement& b) { return a.m.t < b.m.t; });
  // Mark what lies in a still window (t_start, t_end]; both lists are in time order.
  std::size_t r = 0;
  for (ScheduledMeasurement& m : out) {
    while (r < rest.size() && rest[r].t_end < m.m.t) ++r;
    m.still = r < rest.size() && m.m.t > rest[r].t_start;
  }
  return out;
}

EarthModelOptions ProcessingEarth(const Dataset& d, const FilterOptions& options) {
  EarthModelOptions earth = d.info.earth;
  if (options.force_flat_earth && !earth.flat_earth) {
    earth.flat_earth = true;
    earth.flat_gravity = std::numeric_limits<double>::quiet_NaN();  // normal gravity at the origin
  }
  return earth;
}

Trajectory RunFilter(const Dataset& d, const FilterOptions& options,
                     std::vector<SmootherEpoch>* smoother) {
  FilterOptions opt = options;
  if (opt.noise_from_dataset) opt.noise = d.info.imu_noise;
  opt.noise_from_dataset = false;
  opt.unmodelled = d.info.imu_unmodelled;
  opt.record_for_smoother = smoother != nullptr;
  const EarthModelOptions earth = ProcessingEarth(d, opt);
  NominalState x0;
  ErrorCovariance P0;
  InitialFromDataset(d, earth, &x0, &P0);
  if (opt.unmodelled_noise && !opt.unmodelled.IsZero()) {
    // The unmodelled errors' part that is constant while the vessel is level is a bias: it
    // widens the bias prior.
    const double g = std::abs(EarthModel(earth).Gravity(x0.nav.pos_llh_or_ned)(2));
    UnmodelledBiasPrior(opt.unmodelled, g, &P0);
  }
  ErrorStateFilter f(opt, earth, x0, P0);

  std::vector<std::unique_ptr<MeasurementModel>> models;
  const std::vector<ScheduledMeasurement> meas = ScheduleMeasurements(d, opt, f.earth(), &models);
  // Output epochs: every fix time after the start (also when updates are off, as for `ins`) and
  // every measurement time.
  std::vector<TimeNs> epochs;
  const TimeNs gnss_latency = SecondsToNs(d.info.gnss.latency);
  for (const GnssFix& fix : d.gnss)
    if (fix.t - gnss_latency > x0.nav.t) epochs.push_back(fix.t - gnss_latency);
  for (const ScheduledMeasurement& m : meas) epochs.push_back(m.m.t);
  std::sort(epochs.begin(), epochs.end());
  epochs.erase(std::unique(epochs.begin(), epochs.end()), epochs.end());
  // For the smoother, key epochs inside the gaps: no step between record epochs longer than
  // key_interval (a last step shorter than a quarter of it merged), as the smoothers' states.
  std::vector<bool> is_key(epochs.size(), false);
  if (smoother) {
    const TimeNs key = SecondsToNs(opt.key_interval);
    const TimeNs t_end = d.imu.empty() ? x0.nav.t : d.imu.back().t;
    std::vector<TimeNs> all;
    std::vector<bool> keyed;
    TimeNs last = x0.nav.t;
    const auto fill_to = [&](TimeNs to) {
      while (to - last > key + key / 4) {
        last += key;
        all.push_back(last);
        keyed.push_back(true);
      }
    };
    for (const TimeNs te : epochs) {
      if (te > t_end) break;
      fill_to(te);
      all.push_back(te);
      keyed.push_back(false);
      last = te;
    }
    fill_to(t_end);
    epochs = std::move(all);
    is_key = std::move(keyed);
  }

  Trajectory out;
  for (const auto& m : models) out.innovation_kinds.push_back({m->kind(), m->components()});
  out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P()));
  if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
  if (smoother) {
    smoother->clear();
    SmootherEpoch s;
    s.predicted = s.updated = f.state();
    s.P_predicted = s.P_updated = f.P();
    smoother->push_back(s);
  }
  std::size_t ei = 0, mi = 0;
  TimeNs t_prev = x0.nav.t;
  // IMU gaps: the row's rates held over the gap in steps of the data set's interval, with the
  // gap's extra noise (core/imu_faults.h).
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  const auto propagate = [&](const ImuIncrement& part) {
    for (const ImuIncrement& p : SplitImuGap(part, nominal, opt.imu_gap)) f.Propagate(p);
  };
  for (const ImuSample& s : d.imu) {
    const ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
    const bool gap = SplitImuGap(inc, nominal, opt.imu_gap).size() > 1;
    if (gap) {
      const auto q = ImuGapNoise(NsToSeconds(inc.dt), opt.imu_gap);
      f.SetGapNoise(q.first, q.second);
    }
    TimeNs cur = t_prev;
    while (ei < epochs.size() && epochs[ei] <= s.t) {
      const bool key = is_key[ei];
      const TimeNs te = epochs[ei++];
      if (te > cur) {
        propagate(inc.Part(te - cur));
        cur = te;
      }
      f.FlushCovariance();
      SmootherEpoch se;
      se.key = key;
      if (smoother) {
        se.predicted = f.state();
        se.P_predicted = f.P();
        se.Phi = f.transition();
      }
      for (; mi < meas.size() && meas[mi].m.t == te; ++mi) {
        if (!opt.updates) continue;
        f.HoldHeading(opt.hold_heading_at_rest && meas[mi].still);
        out.innovations.push_back(f.Update(*meas[mi].model, meas[mi].m,
                                           meas[mi].R_gain.size() ? &meas[mi].R_gain : nullptr,
                                           !meas[mi].aiding));
        f.HoldHeading(false);
      }
      if (smoother) {
        // A re-acquisition's scaling P -> D P D is part of this epoch's transition: the smoother
        // sees the prediction scaled as the update did, and Phi -> D Phi, so P- = Phi P+ Phi^T +
        // Q still holds with Q >= 0 (D Q D). Taken as process noise instead (P- scaled, Phi
        // not), P- - Phi P+ Phi^T is indefinite (the bias block unscaled, its cross terms
        // scaled), and the backward pass gave negative variances (docs/estimators.md).
        if (f.covariance_scale() != 1.0) {
          const Vector15d& D = f.covariance_scaling();
          se.P_predicted = D.asDiagonal() * se.P_predicted * D.asDiagonal();
          se.Phi = D.asDiagonal() * se.Phi;
        }
        se.updated = f.state();
        se.P_updated = f.P();
        smoother->push_back(se);
        f.ResetTransition();
      }
      if (!key) out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P()));
    }
    if (s.t > cur) propagate(inc.Part(s.t - cur));
    if (gap) f.SetGapNoise(0.0, 0.0);
    if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
    t_prev = s.t;
  }
  out.log = f.log();
  return out;
}

}  // namespace seanav
