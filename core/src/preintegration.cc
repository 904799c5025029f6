#include "seanav/core/preintegration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "seanav/core/earth.h"
#include "seanav/core/so3.h"

namespace seanav {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// Scalar coefficients of the constant-rate kernels, t = |a| (docs/preintegration.md, "Kernels"):
//   Jl(a)     = I + A K + B K^2,        A = (1 - cos t)/t^2,  B = (t - sin t)/t^3
//   Gamma2(a) = I/2 + B K + D K^2,      D = (t^2 + 2 cos t - 2)/(2 t^4)
// with K = [a]x, and the derivatives A'/t, B'/t, D'/t (d/da of a scalar s(t) is s'/t a^T).
// Below t = 0.1 the closed forms cancel badly (A'/t loses ~1e-16/t^4), so Taylor series are used
// there; their first omitted terms are below 1e-18.
struct KernelScalars {
  double sinc, A, B, D, dA, dB, dD;  // sinc = sin(t)/t, dX = X'(t)/t
};

KernelScalars KernelCoefficients(double t2) {
  KernelScalars k;
  if (t2 < 1e-2) {
    const double t4 = t2 * t2, t6 = t4 * t2, t8 = t4 * t4;
    k.sinc = 1.0 - t2 / 6.0 + t4 / 120.0 - t6 / 5040.0 + t8 / 362880.0;
    k.A = 0.5 - t2 / 24.0 + t4 / 720.0 - t6 / 40320.0 + t8 / 3628800.0;
    k.B = 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0 + t8 / 39916800.0;
    k.D = 1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0 - t6 / 3628800.0 + t8 / 479001600.0;
    k.dA = -1.0 / 12.0 + t2 / 180.0 - t4 / 6720.0 + t6 / 453600.0;
    k.dB = -1.0 / 60.0 + t2 / 1260.0 - t4 / 60480.0 + t6 / 4989600.0;
    k.dD = -1.0 / 360.0 + t2 / 10080.0 - t4 / 604800.0 + t6 / 59875200.0;
  } else {
    const double t = std::sqrt(t2), s = std::sin(t), c1 = 2.0 * std::pow(std::sin(0.5 * t), 2);
    const double t3 = t2 * t, t4 = t2 * t2, t5 = t4 * t, t6 = t4 * t2;  // c1 = 1 - cos t
    k.sinc = s / t;
    k.A = c1 / t2;
    k.B = (t - s) / t3;
    k.D = (t2 - 2.0 * c1) / (2.0 * t4);
    k.dA = (t * s - 2.0 * c1) / t4;
    k.dB = (c1 * t - 3.0 * (t - s)) / t5;
    k.dD = -1.0 / t4 - s / t5 + 4.0 * c1 / t6;
  }
  return k;
}

// Power series of sum_n c_n Phi^n for Phi = [theta]x, folded with Phi^3 = -t^2 Phi:
// c_0 I + (sum_odd c_n (-t^2)^((n-1)/2)) Phi + (sum_even>=2 c_n (-t^2)^((n-2)/2)) Phi^2.
// Used for the Earth-rotation kernels over a whole preintegration interval, where
// t = w_ie T < 0.3 for T below an hour; 24 terms leave t^24 / 24! of the first.
template <typename Coef>
Matrix3d RotationSeries(const Vector3d& theta, Coef c) {
  const double mt2 = -theta.squaredNorm();
  const Matrix3d K = so3::Hat(theta);
  double a1 = 0.0, a2 = 0.0, pw1 = 1.0, pw2 = 1.0;
  for (int n = 1; n <= 24; ++n) {
    if (n % 2) {
      a1 += c(n) * pw1;
      pw1 *= mt2;
    } else {
      a2 += c(n) * pw2;
      pw2 *= mt2;
    }
  }
  return c(0) * Matrix3d::Identity() + a1 * K + a2 * K * K;
}

// 1/n! for n <= 27 (the series below need n + 3 <= 27).
struct InvFactorials {
  double v[28];
  InvFactorials() {
    v[0] = 1.0;
    for (int n = 1; n < 28; ++n) v[n] = v[n - 1] / n;
  }
};
double InvFactorial(int n) {
  static const InvFactorials table;
  return table.v[n];
}

// The Earth-rotation quantities of one interval T (s): theta = w_ie T (zero in flat mode and
// without Earth rotation, PreintegrationOptions::earth_rotation = false),
//   E = Exp(theta), EmI = E - I (without cancellation), Jl = int_0^1 Exp(s theta) ds,
//   G2 = int_0^1 (1 - s) Exp(s theta) ds, G3 = int_0^1 (1 - s)^2 Exp(s theta) ds,
// the last three from int_0^1 (1 - s)^k s^n ds = k! n! / (n + k + 1)!.
struct EarthRotation {
  Vector3d w = Vector3d::Zero();  // w_ie in e (rad/s)
  Matrix3d E, EmI, Jl, G2, G3;
};

EarthRotation EarthRotationOver(bool rotating, double T) {
  EarthRotation er;
  if (!rotating) {  // no rotation: the kernels are I, I, I/2, I/3
    const Matrix3d I = Matrix3d::Identity();
    er.EmI.setZero();
    er.E = I;
    er.Jl = I;
    er.G2 = 0.5 * I;
    er.G3 = I / 3.0;
    return er;
  }
  er.w = Vector3d(0.0, 0.0, earth::wgs84::kOmegaIe);
  const Vector3d theta = er.w * T;
  er.EmI = RotationSeries(theta, [](int n) { return n == 0 ? 0.0 : InvFactorial(n); });
  er.E = Matrix3d::Identity() + er.EmI;
  er.Jl = RotationSeries(theta, [](int n) { return InvFactorial(n + 1); });
  er.G2 = RotationSeries(theta, [](int n) { return InvFactorial(n + 2); });
  er.G3 = RotationSeries(theta, [](int n) { return 2.0 * InvFactorial(n + 3); });
  return er;
}

}  // namespace

std::string PreintegrationOptions::Validate() const {
  if (std::string e = earth.Validate(); !e.empty()) return "earth: " + e;
  std::ostringstream err;
  if (!FiniteNonNegative(gyro_noise_density))
    err << "gyro_noise_density must be finite and >= 0";
  else if (!FiniteNonNegative(accel_noise_density))
    err << "accel_noise_density must be finite and >= 0";
  else if (!FiniteNonNegative(gyro_bias_rw_density))
    err << "gyro_bias_rw_density must be finite and >= 0";
  else if (!FiniteNonNegative(accel_bias_rw_density))
    err << "accel_bias_rw_density must be finite and >= 0";
  else if (!(gyro_bias_reintegration_threshold > 0.0))
    err << "gyro_bias_reintegration_threshold must be > 0 (rad/s; infinity disables "
           "re-integration)";
  else if (!(accel_bias_reintegration_threshold > 0.0))
    err << "accel_bias_reintegration_threshold must be > 0 (m/s^2; infinity disables "
           "re-integration)";
  else if (const Eigen::Index m = calibration.dim() - kErrorStateDim;
           calibration_reintegration_threshold.size() != 0 &&
           calibration_reintegration_threshold.size() != m)
    err << "calibration_reintegration_threshold has " << calibration_reintegration_threshold.size()
        << " elements for " << m << " calibration elements";
  else if (calibration_reintegration_threshold.size() != 0 &&
           !(calibration_reintegration_threshold.array() > 0.0).all())
    err << "calibration_reintegration_threshold must be > 0";
  return err.str();
}

DeltaRvp PreintegratedDeltas::Corrected(const ImuBias& b) const {
  // With calibration the rotation also depends on b_a (through S_g f): the general form.
  if (calibration.size() > 0) return Corrected(b, calibration);
  const Vector3d dbg = b.gyro - bias.gyro, dba = b.accel - bias.accel;
  DeltaRvp out;
  out.dR = dR * so3::Exp(Vector3d(J_bias.block<3, 3>(0, 0) * dbg));
  out.dv = dv + J_bias.block<3, 3>(3, 0) * dbg + J_bias.block<3, 3>(3, 3) * dba;
  out.dp = dp + J_bias.block<3, 3>(6, 0) * dbg + J_bias.block<3, 3>(6, 3) * dba;
  return out;
}

DeltaRvp PreintegratedDeltas::Corrected(const ImuBias& b, const Eigen::VectorXd& c) const {
  if (c.size() != calibration.size())
    throw std::invalid_argument("PreintegratedDeltas::Corrected: " + std::to_string(c.size()) +
                                " calibration elements for " + std::to_string(calibration.size()));
  const Vector3d dbg = b.gyro - bias.gyro, dba = b.accel - bias.accel;
  const Eigen::VectorXd dc = c - calibration;
  const Eigen::Matrix<double, 9, 1> t =
      J_bias.leftCols<3>() * dbg + J_bias.rightCols<3>() * dba + J_calibration * dc;
  DeltaRvp out;
  out.dR = dR * so3::Exp(Vector3d(t.head<3>()));
  out.dv = dv + t.segment<3>(3);
  out.dp = dp + t.tail<3>();
  return out;
}

Preintegrator::Preintegrator(const PreintegrationOptions& options, const ImuBias& bias)
    : options_(options) {
  if (const std::string e = options.Validate(); !e.empty()) {
    throw std::invalid_argument("PreintegrationOptions: " + e);
  }
  if (flat()) flat_g_ = EarthModel(options.earth).Gravity(Vector3d::Zero());
  n_cal_ = options.calibration.dim() - kErrorStateDim;
  imu_cal_ = HasImuCalibration(options.calibration);
  Reset(bias, Eigen::VectorXd::Zero(n_cal_));
}

void Preintegrator::Reset(const ImuBias& bias) { Reset(bias, Eigen::VectorXd::Zero(n_cal_)); }

void Preintegrator::Reset(const ImuBias& bias, const Eigen::VectorXd& calibration) {
  if (calibration.size() != n_cal_)
    throw std::invalid_argument("Preintegrator: " + std::to_string(calibration.size()) +
                                " calibration elements for " + std::to_string(n_cal_) + " (" +
                                options_.calibration.Describe() + ")");
  d_ = PreintegratedDeltas();
  d_.bias = bias;
  d_.calibration = calibration;
  d_.J_calibration = Eigen::Matrix<double, 9, Eigen::Dynamic>::Zero(9, n_cal_);
  cov_.setZero();
  incs_.clear();
  extra_.clear();
}

namespace {
void CheckInterval(const ImuIncrement& inc) {
  if (inc.dt <= 0) {
    std::ostringstream os;
    os << "Preintegrator::Integrate: interval " << inc.dt << " ns must be > 0";
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

void Preintegrator::Integrate(const ImuIncrement& inc) {
  CheckInterval(inc);
  Step(inc, &d_, &cov_);
  incs_.push_back(inc);
  if (!extra_.empty()) extra_.push_back(Extra::Zero());
}

void Preintegrator::Integrate(const ImuIncrement& inc, const Eigen::Vector3d& gyro_q,
                              const Eigen::Vector3d& accel_q) {
  CheckInterval(inc);
  if (!(gyro_q.allFinite() && accel_q.allFinite() && gyro_q.minCoeff() >= 0.0 &&
        accel_q.minCoeff() >= 0.0))
    throw std::invalid_argument("Preintegrator::Integrate: extra noise must be finite and >= 0");
  Extra e;
  e << gyro_q, accel_q;
  Step(inc, &d_, &cov_, &e);
  if (extra_.empty()) extra_.assign(incs_.size(), Extra::Zero());
  incs_.push_back(inc);
  extra_.push_back(e);
}

void Preintegrator::Restep(PreintegratedDeltas* d, Matrix9d* cov) const {
  for (std::size_t i = 0; i < incs_.size(); ++i)
    Step(incs_[i], d, cov, extra_.empty() ? nullptr : &extra_[i]);
}

void Preintegrator::Relinearize(const ImuBias& bias) { Relinearize(bias, d_.calibration); }

void Preintegrator::Relinearize(const ImuBias& bias, const Eigen::VectorXd& calibration) {
  if (calibration.size() != n_cal_)
    throw std::invalid_argument(
        "Preintegrator::Relinearize: " + std::to_string(calibration.size()) +
        " calibration elements for " + std::to_string(n_cal_));
  PreintegratedDeltas d;
  d.bias = bias;
  d.calibration = calibration;
  d.J_calibration = Eigen::Matrix<double, 9, Eigen::Dynamic>::Zero(9, n_cal_);
  Matrix9d cov = Matrix9d::Zero();
  Restep(&d, &cov);
  d_ = d;
  cov_ = cov;
}

PreintegratedDeltas Preintegrator::Linearization(const ImuBias& b, bool* reintegrated) const {
  return Linearization(b, d_.calibration, reintegrated);
}

PreintegratedDeltas Preintegrator::Linearization(const ImuBias& b, const Eigen::VectorXd& c,
                                                 bool* reintegrated) const {
  if (c.size() != n_cal_)
    throw std::invalid_argument("Preintegrator::Linearization: " + std::to_string(c.size()) +
                                " calibration elements for " + std::to_string(n_cal_));
  bool far = (b.gyro - d_.bias.gyro).lpNorm<Eigen::Infinity>() >
                 options_.gyro_bias_reintegration_threshold ||
             (b.accel - d_.bias.accel).lpNorm<Eigen::Infinity>() >
                 options_.accel_bias_reintegration_threshold;
  const Eigen::VectorXd& th = options_.calibration_reintegration_threshold;
  if (n_cal_ > 0 && th.size() == n_cal_)
    far = far || ((c - d_.calibration).cwiseAbs().array() > th.array()).any();
  if (reintegrated) *reintegrated = far;
  if (!far) return d_;
  PreintegratedDeltas d;
  d.bias = b;
  d.calibration = c;
  d.J_calibration = Eigen::Matrix<double, 9, Eigen::Dynamic>::Zero(9, n_cal_);
  Matrix9d cov = Matrix9d::Zero();
  Restep(&d, &cov);
  return d;
}

// One sample (docs/preintegration.md, "Integration step"): with the bias-corrected increments
// a = dtheta - b_g tau and u = dv - b_a tau, taken as a constant rate and force over the sample,
//   dR' = dR Exp(a),  dv' = dv + dR Jl(a) u,  dp' = dp + dv tau + dR tau Gamma2(a) u,
// exact for a constant rate and force; the error state [dphi, dv, dp] propagates with
//   F = [Exp(a)^T 0 0; -dR [Jl u]x I 0; -dR [tau G2 u]x tau I I]
// and the noise enters through B_a = d/da and B_u = d/du of the same update.
void Preintegrator::Step(const ImuIncrement& inc, PreintegratedDeltas* d, Matrix9d* cov,
                         const Extra* extra) const {
  const double tau = NsToSeconds(inc.dt);
  Vector3d a, u;
  // With IMU calibration: the corrected increments and their Jacobian in the biases and the
  // calibration (6 rows [a; u], the state's columns; core/imu_calibration.h).
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jc;
  if (imu_cal_) {
    const ImuCalibration cal = ImuCalibrationFrom(options_.calibration, d->calibration);
    CorrectImuIncrement(cal, d->bias, tau, inc.dtheta, inc.dv, &a, &u);
    Jc = ImuCorrectionJacobian(options_.calibration, cal, tau, inc.dtheta, inc.dv, a, u);
  } else {
    a = inc.dtheta - d->bias.gyro * tau;
    u = inc.dv - d->bias.accel * tau;
  }
  const KernelScalars k = KernelCoefficients(a.squaredNorm());
  const Matrix3d K = so3::Hat(a);
  const Matrix3d K2 = K * K;
  const Matrix3d I = Matrix3d::Identity();
  const Matrix3d Jl = I + k.A * K + k.B * K2;
  const Matrix3d G2 = 0.5 * I + k.B * K + k.D * K2;
  const Matrix3d Jr = Jl.transpose();
  const Matrix3d ExpA = I + k.sinc * K + k.A * K2;
  const Vector3d axu = a.cross(u), aaxu = a.cross(axu);
  // d(a x (a x u))/da = (a.u) I + a u^T - 2 u a^T
  const Matrix3d M = a.dot(u) * I + a * u.transpose() - 2.0 * u * a.transpose();
  const Matrix3d Uh = so3::Hat(u);
  const Matrix3d dJlu_da =
      -k.A * Uh + k.dA * axu * a.transpose() + k.B * M + k.dB * aaxu * a.transpose();
  const Matrix3d dG2u_da =
      -k.B * Uh + k.dB * axu * a.transpose() + k.D * M + k.dD * aaxu * a.transpose();
  const Vector3d Jlu = Jl * u;
  const Vector3d G2u = tau * (G2 * u);
  const Matrix3d R = d->dR;

  // F = [A 0 0; B I 0; C tau I I] with A = Exp(a)^T, B = -dR [Jl u]x, C = -dR [tau G2 u]x:
  // F Sigma F^T and F J blockwise (15 3x3 products instead of a dense 9x9 triple product).
  const Matrix3d A = ExpA.transpose();
  const Matrix3d B = -R * so3::Hat(Jlu);
  const Matrix3d C = -R * so3::Hat(G2u);
  Eigen::Matrix<double, 9, 3> Ba, Bu;  // d/da and d/du of [dphi', dv', dp']
  Ba.block<3, 3>(0, 0) = Jr;
  Ba.block<3, 3>(3, 0) = R * dJlu_da;
  Ba.block<3, 3>(6, 0) = tau * (R * dG2u_da);
  Bu.block<3, 3>(0, 0).setZero();
  Bu.block<3, 3>(3, 0) = R * Jl;
  Bu.block<3, 3>(6, 0) = tau * (R * G2);

  const Matrix9d& S = *cov;
  Eigen::Matrix<double, 9, 9> Tm;  // F Sigma, block rows
  for (int j = 0; j < 3; ++j) {
    const auto S0 = S.block<3, 3>(0, 3 * j), S1 = S.block<3, 3>(3, 3 * j),
               S2 = S.block<3, 3>(6, 3 * j);
    Tm.block<3, 3>(0, 3 * j).noalias() = A * S0;
    Tm.block<3, 3>(3, 3 * j).noalias() = B * S0;
    Tm.block<3, 3>(3, 3 * j) += S1;
    Tm.block<3, 3>(6, 3 * j).noalias() = C * S0;
    Tm.block<3, 3>(6, 3 * j) += tau * S1 + S2;
  }
  // A white noise of density N gives an increment variance N^2 tau (docs/conventions.md).
  const double qg = options_.gyro_noise_density * options_.gyro_noise_density * tau;
  const double qa = options_.accel_noise_density * options_.accel_noise_density * tau;
  Matrix9d Sn;
  if (extra) {  // per-axis densities: B diag(N^2 + q) B^T tau
    const Eigen::Vector3d vg = Eigen::Vector3d::Constant(qg) + tau * extra->head<3>();
    const Eigen::Vector3d va = Eigen::Vector3d::Constant(qa) + tau * extra->tail<3>();
    Sn.noalias() = Ba * vg.asDiagonal() * Ba.transpose();
    Sn.noalias() += Bu * va.asDiagonal() * Bu.transpose();
  } else {
    Sn.noalias() = qg * Ba * Ba.transpose();
    Sn.noalias() += qa * Bu * Bu.transpose();
  }
  for (int i = 0; i < 3; ++i) {  // (F Sigma) F^T, upper block triangle, then mirrored
    const auto T0 = Tm.block<3, 3>(3 * i, 0), T1 = Tm.block<3, 3>(3 * i, 3),
               T2 = Tm.block<3, 3>(3 * i, 6);
    if (i == 0) Sn.block<3, 3>(0, 0).noalias() += T0 * A.transpose();
    if (i <= 1) {
      Sn.block<3, 3>(3 * i, 3).noalias() += T0 * B.transpose();
      Sn.block<3, 3>(3 * i, 3) += T1;
    }
    Sn.block<3, 3>(3 * i, 6).noalias() += T0 * C.transpose();
    Sn.block<3, 3>(3 * i, 6) += tau * T1 + T2;
  }
  Sn.block<3, 3>(3, 0) = Sn.block<3, 3>(0, 3).transpose();
  Sn.block<3, 3>(6, 0) = Sn.block<3, 3>(0, 6).transpose();
  Sn.block<3, 3>(6, 3) = Sn.block<3, 3>(3, 6).transpose();
  // The diagonal blocks are symmetric in exact arithmetic; keep them so in floating point.
  for (int i = 0; i < 3; ++i) {
    const Matrix3d D = Sn.block<3, 3>(3 * i, 3 * i);
    Sn.block<3, 3>(3 * i, 3 * i) = 0.5 * (D + D.transpose());
  }
  *cov = Sn;
  // Bias Jacobians: J' = F J - tau [Ba Bu] (a depends on b_g through -tau, u on b_a).
  Matrix96d& J = d->J_bias;
  const Eigen::Matrix<double, 3, 6> J0 = J.topRows<3>(), J1 = J.middleRows<3>(3);
  J.topRows<3>() = A * J0;
  J.middleRows<3>(3) += B * J0;
  J.bottomRows<3>() += C * J0 + tau * J1;
  if (imu_cal_) {
    // With calibration, a and u depend on the biases and the terms as Jc says:
    // J' = F J + Ba da/dx + Bu du/dx, for the bias columns and the calibration's alike.
    J.noalias() += Ba * Jc.block<3, 6>(0, kBg) + Bu * Jc.block<3, 6>(3, kBg);
    Eigen::Matrix<double, 9, Eigen::Dynamic>& Jk = d->J_calibration;
    const Eigen::MatrixXd K0 = Jk.topRows<3>(), K1 = Jk.middleRows<3>(3);
    Jk.topRows<3>() = A * K0;
    Jk.middleRows<3>(3) += B * K0;
    Jk.bottomRows<3>() += C * K0 + tau * K1;
    Jk.noalias() += Ba * Jc.topRightCorner(3, n_cal_) + Bu * Jc.bottomRightCorner(3, n_cal_);
  } else {
    J.leftCols<3>() -= tau * Ba;
    J.rightCols<3>() -= tau * Bu;
  }

  d->dp += d->dv * tau + R * G2u;
  d->dv += R * Jlu;
  d->dR = R * ExpA;
  d->dt += inc.dt;
}

Matrix15d Preintegrator::ResidualCovariance() const {
  Matrix15d C = Matrix15d::Zero();
  C.topLeftCorner<9, 9>() = cov_;
  const double T = dt_s();
  C.block<3, 3>(9, 9) =
      options_.gyro_bias_rw_density * options_.gyro_bias_rw_density * T * Matrix3d::Identity();
  C.block<3, 3>(12, 12) =
      options_.accel_bias_rw_density * options_.accel_bias_rw_density * T * Matrix3d::Identity();
  return C;
}

Vector3d GravitationEcef(const Vector3d& r, Matrix3d* dG_dr, GravityGradient method) {
  const Vector3d w(0.0, 0.0, earth::wgs84::kOmegaIe);
  const Vector3d G = earth::NormalGravityEcef(r) + w.cross(w.cross(r));
  if (dG_dr && method == GravityGradient::kNumerical) {
    // Truncation h^2 |d3G| / 6 ~ 4e-17 1/s^2 and rounding ~1e-14 / h for h = 10 m.
    const double h = 10.0;
    for (int i = 0; i < 3; ++i) {
      Vector3d d = Vector3d::Zero();
      d(i) = h;
      dG_dr->col(i) = (GravitationEcef(r + d) - GravitationEcef(r - d)) / (2.0 * h);
    }
  } else if (dG_dr) {
    // Point mass plus J2 (the J2 gravitation model, Groves 2013, Ch. 2):
    //   G = -mu r / |r|^3 - k [f r + 2 z |r|^-5 e_z],  k = 3/2 mu J2 a^2,  f = |r|^-5 - 5 z^2
    //   |r|^-7,
    // differentiated by hand: d(f r)/dr = f I + r grad(f)^T with
    //   grad(f) = (-5 |r|^-7 + 35 z^2 |r|^-9) r - 10 z |r|^-7 e_z.
    constexpr double kJ2 = 1.082629821313e-3;  // WGS-84 normal field (NIMA TR8350.2, Table 3.3)
    const double mu = earth::wgs84::kGM, a = earth::wgs84::kA;
    const double k = 1.5 * mu * kJ2 * a * a;
    const double n2 = r.squaredNorm(), n = std::sqrt(n2);
    const double i3 = 1.0 / (n2 * n), i5 = i3 / n2, i7 = i5 / n2, i9 = i7 / n2;
    const double z = r.z();
    const Vector3d ez = Vector3d::UnitZ();
    const Matrix3d I = Matrix3d::Identity();
    const double f = i5 - 5.0 * z * z * i7;
    const Vector3d grad_f = (-5.0 * i7 + 35.0 * z * z * i9) * r - 10.0 * z * i7 * ez;
    *dG_dr =
        -mu * (i3 * I - 3.0 * i5 * r * r.transpose()) -
        k * (f * I + r * grad_f.transpose() + 2.0 * ez * (i5 * ez - 5.0 * z * i7 * r).transpose());
  }
  return G;
}

namespace {

// Whether the interval's frame turns: e rotates at w_ie in the full model, unless the options
// take it as inertial (earth_rotation = false); never in flat mode.
bool Rotating(const Preintegrator& pim) { return !pim.flat() && pim.options().earth_rotation; }

// The field the equations of motion of the interval's frame take as "gravity", at a state
// position, and its gradient: in the inertial frame I = e(t_i) the gravitation G
// (GravitationEcef); with ECEF taken as inertial (earth_rotation = false) gravitation plus
// centrifugal, the normal gravity g = G - w x (w x r) with gradient dG/dr - W W, W = [w_ie]x
// (so that the sensed specific force of a vessel at rest balances it); the flat model's
// constant gravity (no rotation, so gravity is gravitation).
Vector3d GravitationAt(const Preintegrator& pim, const Vector3d& r, Matrix3d* grad) {
  if (pim.flat()) {
    if (grad) grad->setZero();
    return pim.flat_gravity();
  }
  if (!pim.options().earth_rotation) {
    if (grad) {
      GravitationEcef(r, grad, pim.options().gravity_gradient);
      const Matrix3d W = so3::Hat(Vector3d(0.0, 0.0, earth::wgs84::kOmegaIe));
      *grad -= W * W;
    }
    return earth::NormalGravityEcef(r);
  }
  return GravitationEcef(r, grad, pim.options().gravity_gradient);
}

}  // namespace

Vector15d ImuResidual(const Preintegrator& pim, const PreintegratedDeltas& deltas,
                      const ImuState& s_i, const ImuState& s_j, ImuResidualJacobians* jacobians) {
  return ImuResidual(pim, deltas, s_i, s_j, deltas.calibration, jacobians, nullptr);
}

Vector15d ImuResidual(const Preintegrator& pim, const PreintegratedDeltas& deltas,
                      const ImuState& s_i, const ImuState& s_j, const Eigen::VectorXd& c,
                      ImuResidualJacobians* jacobians,
                      Eigen::Matrix<double, 15, Eigen::Dynamic>* J_calibration) {
  if (c.size() != deltas.calibration.size())
    throw std::invalid_argument("ImuResidual: " + std::to_string(c.size()) +
                                " calibration elements for " +
                                std::to_string(deltas.calibration.size()));
  const double T = NsToSeconds(deltas.dt);
  const EarthRotation er = EarthRotationOver(Rotating(pim), T);
  const Vector3d& w = er.w;
  const Matrix3d Ri = s_i.q_wb.toRotationMatrix(), Rj = s_j.q_wb.toRotationMatrix();
  const Matrix3d Rit = Ri.transpose();
  Matrix3d dGi, dGj;
  Matrix3d* pdGi = jacobians ? &dGi : nullptr;
  Matrix3d* pdGj = jacobians ? &dGj : nullptr;
  const Vector3d Gi = GravitationAt(pim, s_i.p_w, pdGi), Gj = GravitationAt(pim, s_j.p_w, pdGj);
  // Gravitation integrals with G_e linear in time between the states (docs/preintegration.md,
  // "Gravitation integrals").
  const Vector3d Gv = T * (er.G2 * Gi + (er.Jl - er.G2) * Gj);
  const Vector3d Gp = T * T * (er.G3 * Gi + (er.G2 - er.G3) * Gj);
  // In the inertial frame I = e(t_i); E r_j - r_i written as (E - I) r_j + (r_j - r_i).
  const Vector3d dr = er.EmI * s_j.p_w + (s_j.p_w - s_i.p_w);
  const Vector3d V = (s_j.v_w - s_i.v_w) + er.EmI * s_j.v_w + w.cross(dr) - Gv;
  const Vector3d P = dr - (s_i.v_w + w.cross(s_i.p_w)) * T - Gp;

  const Vector3d dbg = s_i.bias.gyro - deltas.bias.gyro, dba = s_i.bias.accel - deltas.bias.accel;
  Vector3d phi_b = deltas.J_bias.block<3, 3>(0, 0) * dbg;
  Vector3d dv =
      deltas.dv + deltas.J_bias.block<3, 3>(3, 0) * dbg + deltas.J_bias.block<3, 3>(3, 3) * dba;
  Vector3d dp =
      deltas.dp + deltas.J_bias.block<3, 3>(6, 0) * dbg + deltas.J_bias.block<3, 3>(6, 3) * dba;
  const bool has_cal = c.size() > 0;
  if (has_cal) {
    // The calibration's first-order correction from its linearization point, and the rotation's
    // dependence on b_a (through S_g f; exactly zero without calibration).
    const Eigen::Matrix<double, 9, 1> t = deltas.J_calibration * (c - deltas.calibration);
    phi_b += deltas.J_bias.block<3, 3>(0, 3) * dba + t.head<3>();
    dv += t.segment<3>(3);
    dp += t.tail<3>();
  }
  const Matrix3d dR = deltas.dR * so3::Exp(phi_b);

  const Matrix3d X = dR.transpose() * Rit * er.E * Rj;
  const Vector3d rR = so3::Log(X);
  const Vector3d RtV = Rit * V, RtP = Rit * P;
  Vector15d res;
  res.segment<3>(0) = rR;
  res.segment<3>(3) = RtV - dv;
  res.segment<3>(6) = RtP - dp;
  res.segment<3>(9) = s_j.bias.gyro - s_i.bias.gyro;
  res.segment<3>(12) = s_j.bias.accel - s_i.bias.accel;

  if (jacobians) {
    // Columns [dr 0, dtheta 3, dv 6, db_g 9, db_a 12]; rows [R 0, v 3, p 6, b_g 9, b_a 12].
    const Matrix3d I = Matrix3d::Identity();
    const Matrix3d Jri = so3::RightJacobianInverse(rR);
    const Matrix3d W = so3::Hat(w);
    Matrix15d& Ji = jacobians->J_i;
    Matrix15d& Jj = jacobians->J_j;
    Ji.setZero();
    Jj.setZero();
    Ji.block<3, 3>(0, 3) = -Jri * Rj.transpose() * er.E.transpose() * Ri;
    const Matrix3d dRot = -Jri * X.transpose() * so3::RightJacobian(phi_b);
    Ji.block<3, 3>(0, 9) = dRot * deltas.J_bias.block<3, 3>(0, 0);
    if (has_cal) Ji.block<3, 3>(0, 12) = dRot * deltas.J_bias.block<3, 3>(0, 3);
    Ji.block<3, 3>(3, 0) = Rit * (-W - T * er.G2 * dGi);
    Ji.block<3, 3>(3, 3) = so3::Hat(RtV);
    Ji.block<3, 3>(3, 6) = -Rit;
    Ji.block<3, 3>(3, 9) = -deltas.J_bias.block<3, 3>(3, 0);
    Ji.block<3, 3>(3, 12) = -deltas.J_bias.block<3, 3>(3, 3);
    Ji.block<3, 3>(6, 0) = Rit * (-I - T * W - T * T * er.G3 * dGi);
    Ji.block<3, 3>(6, 3) = so3::Hat(RtP);
    Ji.block<3, 3>(6, 6) = -T * Rit;
    Ji.block<3, 3>(6, 9) = -deltas.J_bias.block<3, 3>(6, 0);
    Ji.block<3, 3>(6, 12) = -deltas.J_bias.block<3, 3>(6, 3);
    Ji.block<3, 3>(9, 9) = -I;
    Ji.block<3, 3>(12, 12) = -I;
    Jj.block<3, 3>(0, 3) = Jri;
    Jj.block<3, 3>(3, 0) = Rit * (er.E * W - T * (er.Jl - er.G2) * dGj);
    Jj.block<3, 3>(3, 6) = Rit * er.E;
    Jj.block<3, 3>(6, 0) = Rit * (er.E - T * T * (er.G2 - er.G3) * dGj);
    Jj.block<3, 3>(9, 9) = I;
    Jj.block<3, 3>(12, 12) = I;
    if (J_calibration) {
      const Eigen::Index m = c.size();
      *J_calibration = Eigen::Matrix<double, 15, Eigen::Dynamic>::Zero(15, m);
      if (has_cal) {
        J_calibration->topRows<3>() = dRot * deltas.J_calibration.topRows<3>();
        J_calibration->middleRows<3>(3) = -deltas.J_calibration.middleRows<3>(3);
        J_calibration->middleRows<3>(6) = -deltas.J_calibration.bottomRows<3>();
      }
    }
  } else if (J_calibration) {
    throw std::invalid_argument("ImuResidual: J_calibration needs the state Jacobians too");
  }
  return res;
}

Vector15d ImuResidual(const Preintegrator& pim, const ImuState& s_i, const ImuState& s_j,
                      ImuResidualJacobians* jacobians) {
  return ImuResidual(pim, pim.Linearization(s_i.bias), s_i, s_j, jacobians);
}

ImuState PredictState(const Preintegrator& pim, const ImuState& s_i) {
  const PreintegratedDeltas lin = pim.Linearization(s_i.bias);
  const DeltaRvp d = lin.Corrected(s_i.bias);
  const double T = NsToSeconds(lin.dt);
  const EarthRotation er = EarthRotationOver(Rotating(pim), T);
  const Matrix3d Ri = s_i.q_wb.toRotationMatrix();
  const Matrix3d Et = er.E.transpose();
  const Vector3d vI = s_i.v_w + er.w.cross(s_i.p_w);  // inertial velocity at t_i, in I = e(t_i)
  const Vector3d Gi = GravitationAt(pim, s_i.p_w, nullptr);
  ImuState s_j;
  s_j.bias = s_i.bias;
  s_j.q_wb = so3::QuatFromMatrix(Matrix3d(Et * Ri * d.dR));
  // r_j depends on G(r_j) through the gravitation integral: fixed-point iteration, contracting
  // by ~|grad G| T^2 / 6 (5e-7 for T = 1 s) per pass.
  Vector3d Gj = Gi;
  const Vector3d base = s_i.p_w + vI * T + Ri * d.dp;
  for (int it = 0; it < 3; ++it) {
    s_j.p_w = Et * (base + T * T * (er.G3 * Gi + (er.G2 - er.G3) * Gj));
    Gj = GravitationAt(pim, s_j.p_w, nullptr);
  }
  s_j.p_w = Et * (base + T * T * (er.G3 * Gi + (er.G2 - er.G3) * Gj));
  s_j.v_w = Et * (vI + Ri * d.dv + T * (er.G2 * Gi + (er.Jl - er.G2) * Gj)) - er.w.cross(s_j.p_w);
  return s_j;
}

}  // namespace seanav
