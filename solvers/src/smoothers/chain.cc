#include "chain.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "seanav/core/imu_faults.h"
#include "seanav/core/measurement_calibration.h"
#include "seanav/core/noise.h"
#include "seanav/core/preintegration.h"
#include "seanav/factors/imu_factor.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav::smoothers {
namespace {

// A cost function whose first `rows` residuals (and their Jacobian rows) are `inner`'s times w.
class RowScaledCost final : public ceres::CostFunction {
 public:
  RowScaledCost(const ceres::CostFunction* inner, int rows, double w)
      : inner_(inner), rows_(rows), w_(w) {
    set_num_residuals(inner->num_residuals());
    *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    if (!inner_->Evaluate(p, r, jac)) return false;
    for (int i = 0; i < rows_; ++i) r[i] *= w_;
    if (jac)
      for (std::size_t b = 0; b < parameter_block_sizes().size(); ++b) {
        if (!jac[b]) continue;
        const int size = parameter_block_sizes()[b];
        for (int i = 0; i < rows_ * size; ++i) jac[b][i] *= w_;  // row-major: rows first
      }
    return true;
  }

 private:
  const ceres::CostFunction* inner_;
  int rows_;
  double w_;
};

// The IMU between the states: ImuFactors over their increments (MakeSetup), or
// ImuCalibrationFactors when the preintegration has calibration elements.
class ImuMotion final : public Motion {
 public:
  /// `unmodelled`: the data set's, or zero for none (without the estimated terms).
  /// `gap_q`: per increment of `imu`, an IMU gap's extra noise (ImuGapNoise; 0, 0 outside).
  /// `calibration_threshold`: per calibration element, the move from a factor's linearization
  /// point beyond which it is re-integrated.
  ImuMotion(PreintegrationOptions p, std::vector<std::vector<ImuIncrement>> imu,
            std::vector<std::vector<Eigen::Vector2d>> gap_q, const SmootherOptions& o,
            const ImuBias& initial_bias, const ImuUnmodelledErrors& unmodelled,
            Eigen::VectorXd calibration_threshold)
      : p_(std::move(p)),
        imu_(std::move(imu)),
        gap_q_(std::move(gap_q)),
        o_(o),
        initial_bias_(initial_bias),
        unmodelled_(unmodelled),
        earth_(p_.earth),
        n_cal_(p_.calibration.dim() - kErrorStateDim),
        calibration_threshold_(std::move(calibration_threshold)) {}

  std::unique_ptr<ceres::CostFunction> Factor(std::size_t k, const ImuState& x_k,
                                              ImuState* predicted) const override {
    if (n_cal_ > 0) throw std::logic_error("ImuMotion: a calibrated chain's factor needs c");
    return Make(k, x_k, nullptr, predicted);
  }
  std::unique_ptr<ceres::CostFunction> CalibratedFactor(std::size_t k, const ImuState& x_k,
                                                        const Eigen::VectorXd& c,
                                                        ImuState* predicted) const override {
    if (n_cal_ == 0) return Motion::CalibratedFactor(k, x_k, c, predicted);
    if (c.size() != n_cal_) throw std::logic_error("ImuMotion: calibration of the wrong size");
    return Make(k, x_k, &c, predicted);
  }
  int calibration_size() const override { return n_cal_; }

  bool RelinearizeCalibrated(ceres::CostFunction* f, const ImuState& x_k,
                             const Eigen::VectorXd& c) const override {
    if (n_cal_ == 0) return Relinearize(f, x_k);
    auto* imu = static_cast<factors::ImuCalibrationFactor*>(f);  // made by CalibratedFactor
    const PreintegratedDeltas& lin = imu->preintegrator().deltas();
    const bool bias_moved = BiasMoved(lin.bias, x_k.bias, o_);
    const bool cal_moved =
        ((c - lin.calibration).cwiseAbs().array() > calibration_threshold_.array()).any();
    if (!bias_moved && !cal_moved) return false;
    imu->Relinearize(x_k.bias, c);
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> Make(std::size_t k, const ImuState& x_k,
                                            const Eigen::VectorXd* c, ImuState* predicted) const {
    const ImuBias bias = o_.imu_bias_at_initial ? initial_bias_ : x_k.bias;
    Preintegrator pim(p_, bias);
    if (c) pim.Reset(bias, *c);
    const std::vector<Eigen::Vector2d>& gq = gap_q_.at(k);
    const auto gap = [&](std::size_t j) {
      return std::make_pair(Eigen::Vector3d::Constant(gq[j](0)).eval(),
                            Eigen::Vector3d::Constant(gq[j](1)).eval());
    };
    if (unmodelled_.IsZero()) {
      for (std::size_t j = 0; j < imu_.at(k).size(); ++j) {
        if (gq[j].isZero()) {
          pim.Integrate(imu_[k][j]);
        } else {
          const auto [qg, qa] = gap(j);
          pim.Integrate(imu_[k][j], qg, qa);
        }
      }
    } else {
      // Each increment's extra noise at its rate and kinematic force (the filter's formula,
      // with the attitude of the state k integrated forward and gravity at its position).
      const NominalState n = ToNominalState(earth_, x_k, 0);
      const Eigen::Vector3d g_w =
          ToWorld(earth_, n.nav).C_wn * earth_.Gravity(n.nav.pos_llh_or_ned);
      const Eigen::Matrix3d R_wi = x_k.q_wb.toRotationMatrix();
      Eigen::Vector3d qg, qa;
      for (std::size_t j = 0; j < imu_.at(k).size(); ++j) {
        const ImuIncrement& inc = imu_[k][j];
        const double tau = NsToSeconds(inc.dt);
        const Eigen::Vector3d w = inc.dtheta / tau - bias.gyro;
        const Eigen::Vector3d a =
            inc.dv / tau - bias.accel + (R_wi * pim.deltas().dR).transpose() * g_w;
        UnmodelledImuNoise(unmodelled_, w, a, o_.unmodelled_correlation_time, &qg, &qa);
        const auto [gg, ga] = gap(j);
        pim.Integrate(inc, qg + gg, qa + ga);
      }
    }
    if (predicted) *predicted = PredictState(pim, x_k);
    if (c) return std::unique_ptr<ceres::CostFunction>(factors::ImuCalibrationFactor::Create(pim));
    return std::unique_ptr<ceres::CostFunction>(factors::ImuFactor::Create(pim));
  }

 public:
  // The IMU residual's rotation, velocity and position rows (imu_residual) are whitened apart
  // from its bias rows (ResidualCovariance is block-diagonal, so is its Cholesky factor):
  // scaling them by 1/sqrt(s) multiplies the preintegrated covariance by s.
  std::unique_ptr<ceres::CostFunction> Inflated(const ceres::CostFunction* f,
                                                double s) const override {
    return std::make_unique<RowScaledCost>(f, imu_residual::kBg, 1.0 / std::sqrt(s));
  }

  bool Relinearize(ceres::CostFunction* f, const ImuState& x_k) const override {
    auto* imu = static_cast<factors::ImuFactor*>(f);  // made by Factor
    if (!BiasMoved(imu->preintegrator().deltas().bias, x_k.bias, o_)) return false;
    imu->Relinearize(x_k.bias);
    return true;
  }

 private:
  PreintegrationOptions p_;
  std::vector<std::vector<ImuIncrement>> imu_;       ///< [k]: from nodes[k].t to nodes[k + 1].t
  std::vector<std::vector<Eigen::Vector2d>> gap_q_;  ///< [k][j]: increment j's gap noise
  SmootherOptions o_;
  ImuBias initial_bias_;
  ImuUnmodelledErrors unmodelled_;
  EarthModel earth_;
  int n_cal_ = 0;
  Eigen::VectorXd calibration_threshold_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> Motion::CalibratedFactor(std::size_t k, const ImuState& x_k,
                                                              const Eigen::VectorXd& c,
                                                              ImuState* predicted) const {
  if (c.size() != calibration_size())
    throw std::logic_error("Motion: calibration of the wrong size");
  return Factor(k, x_k, predicted);
}

bool Motion::RelinearizeCalibrated(ceres::CostFunction* f, const ImuState& x_k,
                                   const Eigen::VectorXd& c) const {
  if (c.size() != calibration_size())
    throw std::logic_error("Motion: calibration of the wrong size");
  return Relinearize(f, x_k);
}

Setup MakeSetup(const Dataset& d, const SmootherOptions& o) {
  if (const std::string e = o.Validate(); !e.empty()) throw std::invalid_argument("options: " + e);
  if (d.imu.empty()) throw std::invalid_argument("the data set has no IMU rows");
  Setup s;
  s.earth_options = d.info.earth;
  s.earth = std::make_unique<EarthModel>(s.earth_options);
  s.mechanization.earth = s.earth_options;
  InitialFromDataset(d, s.earth_options, &s.x0, &s.P0);
  s.meas = ScheduleMeasurements(d, o, *s.earth, &s.models);

  PreintegrationOptions p;
  const ImuNoiseParams& n = d.info.imu_noise;
  s.gyro_noise = n.gyro_noise;
  s.accel_noise = n.accel_noise;
  p.gyro_noise_density = n.gyro_noise;
  p.accel_noise_density = n.accel_noise;
  p.gyro_bias_rw_density = n.gyro_bias_rw;
  p.accel_bias_rw_density = n.accel_bias_rw;
  // Honest noise for the unmodelled IMU errors, as the filter's (RunFilter, ErrorStateFilter):
  // the instabilities as bias random walks, the bias-like part widening the bias prior, the rest
  // per increment in the preintegration (ImuMotion).
  // Static calibration blocks (batch's): states of the chain, no longer honest noise.
  s.layout = LayoutOf(o);
  s.calibration_sigma = CalibrationPrior(s.layout, d.info.imu_unmodelled, o);
  const ImuUnmodelledErrors unmodelled = o.unmodelled_noise
                                             ? WithoutEstimated(d.info.imu_unmodelled, s.layout)
                                             : ImuUnmodelledErrors{};
  if (!unmodelled.IsZero()) {
    const double T = o.bias_instability_time;
    p.gyro_bias_rw_density =
        std::sqrt(n.gyro_bias_rw * n.gyro_bias_rw +
                  unmodelled.gyro_bias_instability * unmodelled.gyro_bias_instability / T);
    p.accel_bias_rw_density =
        std::sqrt(n.accel_bias_rw * n.accel_bias_rw +
                  unmodelled.accel_bias_instability * unmodelled.accel_bias_instability / T);
    const double g = std::abs(s.earth->Gravity(s.x0.nav.pos_llh_or_ned)(2));
    UnmodelledBiasPrior(unmodelled, g, &s.P0);
  }
  p.earth = s.earth_options;
  p.earth_rotation = o.earth_rotation;
  p.calibration = s.layout;
  if (const std::string e = p.Validate(); !e.empty())
    throw std::invalid_argument("the data set's IMU noise: " + e);

  // State times: the start, every measurement epoch, and key states inside gaps so that no
  // interval exceeds key_interval (a last step shorter than a quarter of it is merged).
  const TimeNs t0 = s.x0.nav.t, t_end = d.imu.back().t;
  const TimeNs key = SecondsToNs(o.key_interval);
  std::vector<TimeNs> times{t0};
  std::vector<bool> is_key{false};
  const auto fill_to = [&](TimeNs to) {
    while (to - times.back() > key + key / 4) {
      times.push_back(times.back() + key);
      is_key.push_back(true);
    }
  };
  for (const ScheduledMeasurement& m : s.meas) {
    if (m.m.t > t_end) break;
    if (m.m.t == times.back()) continue;
    fill_to(m.m.t);
    times.push_back(m.m.t);
    is_key.push_back(false);
  }
  fill_to(t_end);
  if (t_end - times.back() >= key / 4) {
    times.push_back(t_end);
    is_key.push_back(true);
  }
  s.nodes.resize(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    s.nodes[k].t = times[k];
    s.nodes[k].key = is_key[k];
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.meas.size(); ++i) {
    while (k < times.size() && times[k] < s.meas[i].m.t) ++k;
    if (k == times.size()) break;  // after the last IMU row: not used
    s.nodes[k].measurements.push_back(i);
  }

  // The IMU rows split at the state times: imu[k] from nodes[k].t to nodes[k + 1].t.
  std::vector<std::vector<ImuIncrement>> imu(times.size() > 0 ? times.size() - 1 : 0);
  std::vector<std::vector<Eigen::Vector2d>> gap_q(imu.size());
  // IMU gaps: the row's rates held over the gap in steps of the data set's interval, with the
  // gap's extra noise (core/imu_faults.h), as the filter propagates them.
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  Eigen::Vector2d row_q = Eigen::Vector2d::Zero();
  const auto add = [&](std::size_t j, const ImuIncrement& part) {
    for (const ImuIncrement& piece : SplitImuGap(part, nominal, o.imu_gap)) {
      imu[j].push_back(piece);
      gap_q[j].push_back(row_q);
    }
  };
  std::size_t next = 1;  // the next state to reach
  TimeNs t_prev = t0;
  s.nodes[0].w_ib_b = s.nodes[0].w_ib_b_before = d.imu.front().w_b;
  s.nodes[0].f_b = s.nodes[0].f_b_before = d.imu.front().f_b;
  s.nodes[0].rate_dt = NsToSeconds(nominal);
  const ImuSample* before = &d.imu.front();
  for (const ImuSample& row : d.imu) {
    if (row.t <= t_prev) continue;  // rows before the start
    const ImuIncrement inc = ImuIncrement::FromSample(row, t_prev);
    row_q.setZero();
    if (SplitImuGap(inc, nominal, o.imu_gap).size() > 1) {
      const auto q = ImuGapNoise(NsToSeconds(inc.dt), o.imu_gap);
      row_q << q.first, q.second;
    }
    TimeNs cur = t_prev;
    while (next < times.size() && times[next] <= row.t) {
      if (times[next] > cur) {
        add(next - 1, inc.Part(times[next] - cur));
        cur = times[next];
      }
      s.nodes[next].w_ib_b = row.w_b;
      s.nodes[next].f_b = row.f_b;
      s.nodes[next].rate_dt = NsToSeconds(inc.dt);
      s.nodes[next].w_ib_b_before = before->w_b;
      s.nodes[next].f_b_before = before->f_b;
      ++next;
    }
    if (row.t > cur && next < times.size()) add(next - 1, inc.Part(row.t - cur));
    t_prev = row.t;
    before = &row;
  }
  // Each node's mean rates (Node::w_ib_b_mean): over the rows of the kSmootherRateSpan centred
  // on it, the row that holds its time left out, from running sums of the raw increments. Only
  // the lever arm's and the time offset's regressors read them: the sums (56 bytes a row, half a
  // gigabyte for a day at 100 Hz) are made only for those blocks.
  if (HasMeasurementCalibration(s.layout)) {
    const std::size_t nr = d.imu.size();
    std::vector<Eigen::Vector3d> sum_w(nr + 1, Eigen::Vector3d::Zero()),
        sum_f(nr + 1, Eigen::Vector3d::Zero());
    std::vector<double> sum_t(nr + 1, 0.0);
    for (std::size_t i = 0; i < nr; ++i) {
      const double dt = i > 0 ? NsToSeconds(d.imu[i].t - d.imu[i - 1].t) : 0.0;
      sum_w[i + 1] = sum_w[i] + d.imu[i].w_b * dt;
      sum_f[i + 1] = sum_f[i] + d.imu[i].f_b * dt;
      sum_t[i + 1] = sum_t[i] + dt;
    }
    const TimeNs half = SecondsToNs(kSmootherRateSpan / 2);
    const auto first_after = [&](TimeNs t) {  // index of the first row with row.t > t
      return static_cast<std::size_t>(
          std::upper_bound(d.imu.begin(), d.imu.end(), t,
                           [](TimeNs x, const ImuSample& r) { return x < r.t; }) -
          d.imu.begin());
    };
    for (Node& node : s.nodes) {
      const std::size_t lo = first_after(node.t - half), hi = first_after(node.t + half);
      // The row holding node.t: the first with row.t >= node.t.
      const std::size_t hold = static_cast<std::size_t>(
          std::lower_bound(d.imu.begin(), d.imu.end(), node.t,
                           [](const ImuSample& r, TimeNs x) { return r.t < x; }) -
          d.imu.begin());
      Eigen::Vector3d w = sum_w[hi] - sum_w[lo], f = sum_f[hi] - sum_f[lo];
      double T = sum_t[hi] - sum_t[lo];
      if (hold >= lo && hold < hi) {
        w -= sum_w[hold + 1] - sum_w[hold];
        f -= sum_f[hold + 1] - sum_f[hold];
        T -= sum_t[hold + 1] - sum_t[hold];
      }
      node.w_ib_b_mean = T > 0.0 ? Eigen::Vector3d(w / T) : node.w_ib_b;
      node.f_b_mean = T > 0.0 ? Eigen::Vector3d(f / T) : node.f_b;
    }
  }
  for (std::size_t j = 0; j < imu.size(); ++j)
    if (imu[j].empty())
      throw std::invalid_argument("no IMU rows between the states at t = " + FormatTime(times[j]) +
                                  " s and " + FormatTime(times[j + 1]) + " s");
  // The lever arm and the time offset do not enter the preintegration: never re-integrate for
  // them.
  Eigen::VectorXd threshold = o.relinearize_calibration * s.calibration_sigma;
  for (const char* b : {"lever_arm", "time_offset"})
    if (s.layout.Has(b))
      threshold.segment(s.layout.Offset(b) - kErrorStateDim, s.layout.Size(b))
          .setConstant(std::numeric_limits<double>::infinity());
  s.motion =
      std::make_unique<ImuMotion>(std::move(p), std::move(imu), std::move(gap_q), o,
                                  ImuBias{s.x0.b_g, s.x0.b_a}, unmodelled, std::move(threshold));
  return s;
}

const Eigen::MatrixXd& FactorCovariance(const ScheduledMeasurement& m) {
  return m.R_gain.size() ? m.R_gain : m.m.R;
}

MeasurementContext NodeContext(const Setup& s, std::size_t k, const ImuState& x) {
  const Node& node = s.nodes[k];
  MeasurementContext c = MakeContext(*s.earth, x, node.w_ib_b, node.f_b);
  SetInputNoise(s.gyro_noise, s.accel_noise, node.rate_dt, &c);
  return c;
}

void StateBlocks::Set(const ImuState& s) {
  const Eigen::Vector4d qc = s.q_wb.normalized().coeffs();
  std::copy(s.p_w.data(), s.p_w.data() + 3, p);
  std::copy(qc.data(), qc.data() + 4, q);
  std::copy(s.v_w.data(), s.v_w.data() + 3, v);
  std::copy(s.bias.gyro.data(), s.bias.gyro.data() + 3, bg);
  std::copy(s.bias.accel.data(), s.bias.accel.data() + 3, ba);
}

ImuState StateBlocks::Get() const {
  ImuState s;
  s.p_w = Eigen::Map<const Eigen::Vector3d>(p);
  s.q_wb = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(q)).normalized();
  s.v_w = Eigen::Map<const Eigen::Vector3d>(v);
  s.bias.gyro = Eigen::Map<const Eigen::Vector3d>(bg);
  s.bias.accel = Eigen::Map<const Eigen::Vector3d>(ba);
  return s;
}

double* StateBlocks::block(int i) {
  double* const b[5] = {p, q, v, bg, ba};
  return b[i];
}

Linearized Linearize(const ceres::CostFunction& f, const ceres::LossFunction* loss,
                     double const* const* params) {
  using RowMajor =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxResiduals, 4>;
  static const factors::RightQuaternionManifold kQuaternion;
  static constexpr int kTangentOffset[5] = {tangent::kPos, tangent::kAtt, tangent::kVel,
                                            tangent::kBg, tangent::kBa};
  const int m = f.num_residuals();
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  const int nb_all = static_cast<int>(sizes.size());
  if (nb_all != 5 && nb_all != 6 && nb_all != 10 && nb_all != 11)
    throw std::logic_error("a smoother factor reads 5, 6, 10 or 11 parameter blocks");
  if (m > kMaxResiduals) throw std::logic_error("a smoother factor has more than 15 residuals");
  const bool calibrated = nb_all % 5 == 1;          // then the last block is the calibration
  const int nb = calibrated ? nb_all - 1 : nb_all;  // the states' blocks
  RowMajor jac[10];
  double* jp[11];
  for (int i = 0; i < nb; ++i) {
    jac[i].resize(m, sizes[static_cast<std::size_t>(i)]);
    jp[i] = jac[i].data();
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac_c;
  if (calibrated) {
    jac_c.resize(m, sizes[static_cast<std::size_t>(nb)]);
    jp[nb] = jac_c.data();
  }
  Linearized l;
  l.r.resize(m);
  if (!f.Evaluate(params, l.r.data(), jp) || !l.r.allFinite())
    throw std::runtime_error("a factor could not be evaluated (non-finite residual)");
  Eigen::MatrixXd Jc = jac_c;  // the calibration block is Euclidean: its tangent is itself
  FactorJacobian J = FactorJacobian::Zero(m, kErrorStateDim * (nb / 5));
  for (int i = 0; i < nb; ++i) {
    const int col = kErrorStateDim * (i / 5) + kTangentOffset[i % 5];
    const RowMajor& a = jac[i];
    if (i % 5 == 1) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
      kQuaternion.PlusJacobian(params[i], plus.data());
      J.middleCols<3>(col) = a * plus;
    } else {
      J.middleCols<3>(col) = a;
    }
  }
  const double sq = l.r.squaredNorm();
  l.g = J.transpose() * l.r;
  if (Jc.size()) l.gc = Jc.transpose() * l.r;
  if (loss == nullptr) {
    l.J = std::move(J);
    l.Jc = std::move(Jc);
    return l;
  }
  double rho[3];
  loss->Evaluate(sq, rho);
  l.g *= rho[1];
  if (Jc.size()) l.gc *= rho[1];
  // The Gauss-Newton Hessian of 1/2 rho(|r|^2): J^T (rho' I + 2 rho'' r r^T) J. Along r the
  // curvature rho' + 2 rho'' |r|^2 turns negative deep in a redescending loss (Cauchy beyond
  // |r| = 1): there the residual carries no information, so it is clamped at 0.
  const double along = std::max(0.0, rho[1] + 2.0 * rho[2] * sq);
  if (sq > 0.0) {
    const ResidualVector u = l.r / std::sqrt(sq);
    const Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 2 * kErrorStateDim> uJ =
        u.transpose() * J;
    l.J = std::sqrt(rho[1]) * (J - u * uJ) + std::sqrt(along) * (u * uJ);
    if (Jc.size()) {
      const Eigen::RowVectorXd uJc = u.transpose() * Jc;
      l.Jc = std::sqrt(rho[1]) * (Jc - u * uJc) + std::sqrt(along) * (u * uJc);
    }
  } else {
    l.J = std::sqrt(rho[1]) * J;
    if (Jc.size()) l.Jc = std::sqrt(rho[1]) * Jc;
  }
  return l;
}

void ChainInformation::Resize(std::size_t n, int m, bool ordered) {
  unary.assign(n, Matrix15d::Zero());
  g.assign(n, Vector15d::Zero());
  const std::size_t links = n > 0 ? n - 1 : 0;
  a.assign(links, Matrix15d::Zero());
  c.assign(links, Matrix15d::Zero());
  e.assign(links, Matrix15d::Zero());
  b.assign(m > 0 ? n : 0, Border::Zero(kErrorStateDim, m));
  cc = Eigen::MatrixXd::Zero(m, m);
  gc = Eigen::VectorXd::Zero(m);
  b_link.assign(ordered && m > 0 ? n : 0, Border::Zero(kErrorStateDim, m));
  cc_own.assign(ordered && m > 0 ? n : 0, Eigen::MatrixXd::Zero(m, m));
}

void ChainInformation::Add(std::size_t k, const Linearized& l) {
  constexpr int N = kErrorStateDim;
  if (l.Jc.cols() > 0 && l.Jc.cols() != calibration_size())
    throw std::logic_error("a factor's calibration columns do not match the chain's");
  if (l.Jc.cols() > 0) {
    const Eigen::MatrixXd h_cc = l.Jc.transpose() * l.Jc;
    cc += h_cc;
    gc += l.gc;
    const Border first = l.J.leftCols<N>().transpose() * l.Jc;
    b[k] += first;
    const bool link = l.J.cols() == 2 * N;
    if (link) b[k + 1].noalias() += l.J.rightCols<N>().transpose() * l.Jc;
    if (ordered()) {
      if (link) b_link[k] += first;
      cc_own[link ? k + 1 : k] += h_cc;
    }
  }
  if (l.J.cols() == N) {
    unary[k].noalias() += l.J.transpose() * l.J;
    g[k] += l.g;
    return;
  }
  const Eigen::Matrix<double, Eigen::Dynamic, 2 * N, 0, kMaxResiduals, 2 * N> J = l.J;
  Eigen::Matrix<double, 2 * N, 2 * N> h;
  h.noalias() = J.transpose() * J;
  a[k] += h.topLeftCorner<N, N>();
  c[k] += h.topRightCorner<N, N>();
  e[k] += h.bottomRightCorner<N, N>();
  g[k] += l.g.head<N>();
  g[k + 1] += l.g.tail<N>();
}

Matrix15d ChainInformation::Diagonal(std::size_t k) const {
  Matrix15d d = unary[k];
  if (k > 0) d += e[k - 1];
  if (k + 1 < size()) d += a[k];
  return d;
}

Matrix15d InverseSpd(const Matrix15d& m, const char* what) {
  // Scaled to a unit diagonal first: the state mixes metres with rad/s, and its information
  // spans 12 orders of magnitude.
  const Vector15d d = m.diagonal();
  if (!m.allFinite() || (d.array() <= 0.0).any())
    throw std::runtime_error(std::string(what) + ": the information is not positive definite");
  const Vector15d s = d.cwiseSqrt().cwiseInverse();
  const Matrix15d scaled = s.asDiagonal() * (0.5 * (m + m.transpose())) * s.asDiagonal();
  const Eigen::LLT<Matrix15d> llt(scaled);
  Matrix15d inv_scaled;
  if (llt.info() == Eigen::Success) {
    inv_scaled = llt.solve(Matrix15d::Identity());
  } else {
    // Positive semidefinite to rounding only (a direction left with almost no information, as
    // when every position fix of a window was refused): the eigenvalues floored at 1e-12 of the
    // largest, so the covariance there is large instead of undefined, and counted.
    const Eigen::SelfAdjointEigenSolver<Matrix15d> eig(scaled);
    const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
    if (!(eig.eigenvalues().maxCoeff() > 0.0))
      throw std::runtime_error(std::string(what) + ": the information is not positive definite");
    inv_scaled = eig.eigenvectors() *
                 eig.eigenvalues().cwiseMax(floor).cwiseInverse().asDiagonal() *
                 eig.eigenvectors().transpose();
    ++FlooredInversions();
  }
  const Matrix15d inv = s.asDiagonal() * inv_scaled * s.asDiagonal();
  return 0.5 * (inv + inv.transpose());
}

int& FlooredInversions() {
  thread_local int n = 0;
  return n;
}

std::vector<Matrix15d> Marginals(const ChainInformation& info, CalibrationMarginals* calibration) {
  const std::size_t n = info.size();
  const int m = info.calibration_size();
  std::vector<Matrix15d> s_inv(n), sigma(n);
  using Border = ChainInformation::Border;
  std::vector<Border> y(m > 0 ? n : 0);  // forward: Y_k, then X_k = (T^-1 B)_k
  for (std::size_t k = 0; k < n; ++k) {
    Matrix15d s = info.Diagonal(k);
    if (k > 0) s -= info.c[k - 1].transpose() * s_inv[k - 1] * info.c[k - 1];
    s_inv[k] = InverseSpd(s, "marginal covariances");
    if (m > 0) {
      y[k] = info.b[k];
      if (k > 0) y[k].noalias() -= info.c[k - 1].transpose() * (s_inv[k - 1] * y[k - 1]);
    }
  }
  if (n == 0) return sigma;
  sigma[n - 1] = s_inv[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    const Matrix15d t = s_inv[k] * info.c[k];
    sigma[k] = s_inv[k] + t * sigma[k + 1] * t.transpose();
    sigma[k] = 0.5 * (sigma[k] + sigma[k].transpose());
  }
  if (m == 0) {
    if (calibration) *calibration = {};
    return sigma;
  }
  y[n - 1] = s_inv[n - 1] * y[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) y[k] = s_inv[k] * (y[k] - info.c[k] * y[k + 1]);
  // The Schur complement of T.
  Eigen::MatrixXd schur = info.cc;
  for (std::size_t k = 0; k < n; ++k) schur.noalias() -= info.b[k].transpose() * y[k];
  Eigen::MatrixXd P = InverseSpdX(schur, "marginal covariances of the calibration");
  std::vector<Border> cross(n);
  for (std::size_t k = 0; k < n; ++k) {
    cross[k] = -y[k] * P;
    sigma[k].noalias() -= cross[k] * y[k].transpose();  // + X_k P X_k^T
    sigma[k] = 0.5 * (sigma[k] + sigma[k].transpose());
  }
  if (calibration) {
    calibration->P = std::move(P);
    calibration->cross = std::move(cross);
  }
  return sigma;
}

std::vector<Matrix15d> FilteringInformation(const ChainInformation& info) {
  const std::size_t n = info.size();
  std::vector<Matrix15d> j(n);
  if (n == 0) return j;
  j[0] = info.unary[0];
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Matrix15d inv = InverseSpd(j[k] + info.a[k], "filtering information");
    j[k + 1] = info.unary[k + 1] + info.e[k] - info.c[k].transpose() * inv * info.c[k];
    j[k + 1] = 0.5 * (j[k + 1] + j[k + 1].transpose());
  }
  return j;
}

Matrix15d LagInformation(const ChainInformation& info, const std::vector<Matrix15d>& filtering,
                         std::size_t k, std::size_t n) {
  if (n <= k) return filtering[k];
  Matrix15d r = info.unary[n] + info.e[n - 1];
  for (std::size_t j = n - 1; j > k; --j) {
    const Matrix15d inv = InverseSpd(r, "lag information");
    r = info.unary[j] + info.e[j - 1] + info.a[j] - info.c[j] * inv * info.c[j].transpose();
  }
  const Matrix15d inv = InverseSpd(r, "lag information");
  Matrix15d out = filtering[k] + info.a[k] - info.c[k] * inv * info.c[k].transpose();
  return 0.5 * (out + out.transpose());
}

Eigen::MatrixXd InverseSpdX(const Eigen::MatrixXd& m, const char* what) {
  const Eigen::VectorXd d = m.diagonal();
  if (!m.allFinite() || (d.array() <= 0.0).any())
    throw std::runtime_error(std::string(what) + ": the information is not positive definite");
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const Eigen::LLT<Eigen::MatrixXd> llt(s.asDiagonal() * (0.5 * (m + m.transpose())) *
                                        s.asDiagonal());
  if (llt.info() != Eigen::Success)
    throw std::runtime_error(std::string(what) + ": the information is not positive definite");
  const Eigen::MatrixXd inv =
      s.asDiagonal() * llt.solve(Eigen::MatrixXd::Identity(m.rows(), m.cols())) * s.asDiagonal();
  return 0.5 * (inv + inv.transpose());
}

namespace {

void CheckAugmented(const ChainInformation& info) {
  if (info.calibration_size() == 0 || !info.ordered())
    throw std::logic_error("augmented recursions need an ordered information with calibration");
}

// [[xx, xc], [xc^T, cc]] as one (15 + m) square matrix.
Eigen::MatrixXd Joint(const Matrix15d& xx, const ChainInformation::Border& xc,
                      const Eigen::MatrixXd& cc) {
  const int m = static_cast<int>(cc.rows());
  Eigen::MatrixXd j(kErrorStateDim + m, kErrorStateDim + m);
  j.topLeftCorner<kErrorStateDim, kErrorStateDim>() = xx;
  j.topRightCorner(kErrorStateDim, m) = xc;
  j.bottomLeftCorner(m, kErrorStateDim) = xc.transpose();
  j.bottomRightCorner(m, m) = cc;
  return j;
}

}  // namespace

std::vector<Eigen::MatrixXd> AugmentedFilteringInformation(const ChainInformation& info) {
  CheckAugmented(info);
  constexpr int N = kErrorStateDim;
  const std::size_t n = info.size();
  std::vector<Eigen::MatrixXd> j(n);
  if (n == 0) return j;
  // b[k] - b_link[k]: from the factors whose last state is k.
  const auto own = [&](std::size_t i) -> ChainInformation::Border {
    return info.b[i] - info.b_link[i];
  };
  j[0] = Joint(info.unary[0], own(0), info.cc_own[0]);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    // The joint of (x_k, x_{k+1}, c): x_k's block and its couplings, then eliminate x_k.
    const Matrix15d m11 = j[k].topLeftCorner<N, N>() + info.a[k];
    Eigen::MatrixXd m1(N, j[k].cols());  // x_k against [x_{k+1}; c]
    m1.leftCols<N>() = info.c[k];
    m1.rightCols(j[k].cols() - N) = j[k].topRightCorner(N, j[k].cols() - N) + info.b_link[k];
    Eigen::MatrixXd q =
        Joint(info.unary[k + 1] + info.e[k], own(k + 1),
              j[k].bottomRightCorner(j[k].rows() - N, j[k].cols() - N) + info.cc_own[k + 1]);
    q.noalias() -= m1.transpose() * (InverseSpd(m11, "filtering information") * m1);
    j[k + 1] = 0.5 * (q + q.transpose());
  }
  return j;
}

Eigen::MatrixXd AugmentedLagInformation(const ChainInformation& info,
                                        const std::vector<Eigen::MatrixXd>& filtering,
                                        std::size_t k, std::size_t n) {
  CheckAugmented(info);
  constexpr int N = kErrorStateDim;
  if (n <= k) return filtering[k];
  const int m = info.calibration_size();
  const auto own = [&](std::size_t i) -> ChainInformation::Border {
    return info.b[i] - info.b_link[i];
  };
  // r over [x_j; c]: the factors whose last state is in j..n, with the link j's part on x_j
  // (none at n).
  Eigen::MatrixXd r = Joint(info.unary[n] + info.e[n - 1], own(n), info.cc_own[n]);
  // Adds to `base` (over [x_j; c]) the factors after j through r (over [x_{j+1}; c]) and the
  // link between: x_{j+1} eliminated.
  const auto fold = [&](std::size_t j, Eigen::MatrixXd base) {
    base.topLeftCorner<N, N>() += info.a[j];
    base.topRightCorner(N, m) += info.b_link[j];
    base.bottomLeftCorner(m, N) += info.b_link[j].transpose();
    base.bottomRightCorner(m, m) += r.bottomRightCorner(m, m);
    Eigen::MatrixXd g(N + m, N);  // [x_j; c] against x_{j+1}
    g.topRows<N>() = info.c[j];
    g.bottomRows(m) = r.bottomLeftCorner(m, N);
    base.noalias() -= g * (InverseSpd(r.topLeftCorner<N, N>(), "lag information") * g.transpose());
    return Eigen::MatrixXd(0.5 * (base + base.transpose()));
  };
  for (std::size_t j = n - 1; j > k; --j)
    r = fold(j, Joint(info.unary[j] + info.e[j - 1], own(j), info.cc_own[j]));
  return fold(k, filtering[k]);
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const SmootherOptions& o) {
  switch (o.loss) {
    case SmootherOptions::Loss::kHuber:
      return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    case SmootherOptions::Loss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
    case SmootherOptions::Loss::kNone:
      break;
  }
  return nullptr;
}

ceres::Problem::Options ProblemOptions(bool fast_removal) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = fast_removal;
  return po;
}

ceres::Solver::Options SolverOptions(const SmootherOptions& o, ceres::LinearSolverType solver,
                                     int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = solver;
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  so.function_tolerance = o.function_tolerance;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-20;
  so.logging_type = ceres::SILENT;
  so.initial_trust_region_radius = 1e16;
  return so;
}

bool BiasMoved(const ImuBias& lin, const ImuBias& b, const SmootherOptions& o) {
  return (b.gyro - lin.gyro).lpNorm<Eigen::Infinity>() > o.relinearize_gyro_bias ||
         (b.accel - lin.accel).lpNorm<Eigen::Infinity>() > o.relinearize_accel_bias;
}

std::vector<double*> BlockPointers(StateBlocks* a, StateBlocks* b) {
  std::vector<double*> p;
  for (StateBlocks* s : {a, b})
    if (s)
      for (int i = 0; i < 5; ++i) p.push_back(s->block(i));
  return p;
}

EstimateEpoch Output(const EarthModel& earth, const ImuState& s, TimeNs t,
                     const Matrix15d& P_tangent) {
  const NominalState x = ToNominalState(earth, s, t);
  return ToEstimate(earth, x, TangentCovarianceToFilter(earth, x, P_tangent));
}

EstimateEpoch OutputCalibrated(const EarthModel& earth, const ImuState& s, TimeNs t,
                               const Eigen::MatrixXd& P_tangent, const Eigen::VectorXd& c) {
  constexpr int N = kErrorStateDim;
  const int m = static_cast<int>(c.size());
  if (P_tangent.rows() != N + m || P_tangent.cols() != N + m)
    throw std::logic_error("OutputCalibrated: the covariance is not (15 + m) square");
  return OutputCalibrated(earth, s, t, Matrix15d(P_tangent.topLeftCorner<N, N>()),
                          P_tangent.topRightCorner(N, m), P_tangent.bottomRightCorner(m, m), c);
}

EstimateEpoch OutputCalibrated(const EarthModel& earth, const ImuState& s, TimeNs t,
                               const Matrix15d& P_xx, const Eigen::MatrixXd& P_xc,
                               const Eigen::MatrixXd& P_cc, const Eigen::VectorXd& c) {
  constexpr int N = kErrorStateDim;
  const int m = static_cast<int>(c.size());
  if (P_xc.rows() != N || P_xc.cols() != m || P_cc.rows() != m || P_cc.cols() != m)
    throw std::logic_error("OutputCalibrated: blocks of the wrong size");
  const NominalState x = ToNominalState(earth, s, t);
  Eigen::MatrixXd P(N + m, N + m);
  P.topLeftCorner<N, N>() = TangentCovarianceToFilter(earth, x, P_xx);
  const Eigen::MatrixXd cross = FilterFromTangentJacobian(earth, x) * P_xc;
  P.topRightCorner(N, m) = cross;
  P.bottomLeftCorner(m, N) = cross.transpose();
  P.bottomRightCorner(m, m) = P_cc;
  return ToEstimate(earth, x, P, c);
}

}  // namespace seanav::smoothers
