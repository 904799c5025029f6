#include "seanav/sim/sensors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "seanav/core/earth.h"

namespace seanav::sim {
namespace {

constexpr double kDegPerHour = earth::kDegToRad / 3600.0;    // deg/h -> rad/s
constexpr double kDegPerSqrtHour = earth::kDegToRad / 60.0;  // deg/sqrt(h) -> rad/sqrt(s)
constexpr double kMg = 9.80665e-3;                           // milli-g -> m/s^2

bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::vector<std::string> ImuGradeNames() {
  return {"perfect", "consumer", "industrial", "tactical", "navigation"};
}

// Grade presets. Sources: Groves (2013) Sec. 4.4 and Table 4.1 (grades and their typical
// figures); datasheets of representative parts: consumer InvenSense MPU-9250 / Bosch BMI088
// (noise ~0.01 deg/s/sqrt(Hz), 400 ug/sqrt(Hz), +-1-3 % scale, +-2 % cross-axis), industrial
// Analog Devices ADIS16495 / Xsens MTi-600 (ARW 0.1-0.3 deg/sqrt(h), in-run stability 2-10
// deg/h), tactical Honeywell HG1700 / HG4930 (1-10 deg/h, ARW 0.01-0.05 deg/sqrt(h), ~1 mg,
// scale a few hundred ppm), navigation Honeywell HG9900 (< 0.01 deg/h, ARW ~0.002 deg/sqrt(h),
// < 0.1 mg). The matched part is also what the estimators are told: white noise, bias random
// walk, turn-on bias sigma (the bias prior).
ImuGrade ImuGradePreset(const std::string& name) {
  ImuGrade g;
  g.name = name;
  ImuNoiseParams& m = g.matched;
  RealisticImuParams& r = g.realistic;
  if (name == "perfect") {
    g.description = "no errors at all (round-trip tests)";
  } else if (name == "consumer") {
    g.description =
        "consumer MEMS: ARW 1 deg/sqrt(h), gyro bias 200 deg/h, accel bias 10 mg, scale 0.3 %";
    m.gyro_noise = 1.0 * kDegPerSqrtHour;
    m.accel_noise = 0.25 / 60.0;                 // 0.25 m/s/sqrt(h) (~400 ug/sqrt(Hz))
    m.gyro_bias_rw = 20.0 * kDegPerHour / 60.0;  // 20 deg/h per sqrt(h)
    m.accel_bias_rw = 1.0 * kMg / 60.0;          // 1 mg per sqrt(h)
    m.gyro_bias_sigma = 200.0 * kDegPerHour;
    m.accel_bias_sigma = 10.0 * kMg;
    r.gyro_scale_sigma = r.accel_scale_sigma = 3000e-6;  // up to 1e4 ppm at 3 sigma
    r.gyro_misalignment_sigma = r.accel_misalignment_sigma = 0.5 * earth::kDegToRad;
    r.accel_vertical_coupling_sigma = 1e-3;
    r.gyro_g_sensitivity_sigma = 0.1 * earth::kDegToRad / 9.80665;  // 0.1 deg/s/g
    r.gyro_bias_gm = {30.0 * kDegPerHour, 100.0};
    r.gyro_bias_instability = 20.0 * kDegPerHour;
    r.accel_bias_instability = 0.5 * kMg;
    r.gyro_quantization = 1.3e-6;   // 16 bit over +-250 deg/s, as an angle increment at 100 Hz
    r.accel_quantization = 5.9e-6;  // 16 bit over +-2 g, as a velocity increment at 100 Hz
  } else if (name == "industrial") {
    g.description =
        "industrial MEMS: ARW 0.15 deg/sqrt(h), VRW 0.1 m/s/sqrt(h), gyro bias 10 deg/h, "
        "instability 3 deg/h, accel bias 1 mg, scale 500 ppm";
    m.gyro_noise = 0.15 * kDegPerSqrtHour;      // 4.36e-5 rad/sqrt(s)
    m.accel_noise = 0.1 / 60.0;                 // 1.67e-3 m/s/sqrt(s)
    m.gyro_bias_rw = 2.0 * kDegPerHour / 60.0;  // 2 deg/h per sqrt(h) = 1.62e-7 rad/s/sqrt(s)
    m.accel_bias_rw = 0.1 * kMg / 60.0;         // 0.1 mg per sqrt(h) = 1.63e-5 m/s^2/sqrt(s)
    m.gyro_bias_sigma = 10.0 * kDegPerHour;     // 4.85e-5 rad/s
    m.accel_bias_sigma = 1.0 * kMg;             // 9.81e-3 m/s^2
    r.gyro_scale_sigma = r.accel_scale_sigma = 500e-6;
    r.gyro_misalignment_sigma = r.accel_misalignment_sigma = 0.05 * earth::kDegToRad;
    r.accel_vertical_coupling_sigma = 1e-4;
    r.gyro_g_sensitivity_sigma = 0.005 * earth::kDegToRad / 9.80665;  // 0.005 deg/s/g
    r.gyro_bias_instability = 3.0 * kDegPerHour;
    r.accel_bias_instability = 0.05 * kMg;
  } else if (name == "tactical") {
    g.description =
        "tactical: ARW 0.03 deg/sqrt(h), gyro bias 1 deg/h, accel bias 1 mg, scale 300 ppm";
    m.gyro_noise = 0.03 * kDegPerSqrtHour;
    m.accel_noise = 0.03 / 60.0;
    m.gyro_bias_rw = 0.1 * kDegPerHour / 60.0;
    m.accel_bias_rw = 0.02 * kMg / 60.0;
    m.gyro_bias_sigma = 1.0 * kDegPerHour;
    m.accel_bias_sigma = 1.0 * kMg;
    r.gyro_scale_sigma = r.accel_scale_sigma = 300e-6;
    r.gyro_misalignment_sigma = r.accel_misalignment_sigma = 0.01 * earth::kDegToRad;
    r.accel_vertical_coupling_sigma = 2e-5;
    r.gyro_g_sensitivity_sigma = 1.0 * kDegPerHour / 9.80665;  // 1 deg/h/g
    r.gyro_bias_instability = 0.5 * kDegPerHour;
    r.accel_bias_instability = 0.02 * kMg;
  } else if (name == "navigation") {
    g.description = "navigation: ARW 0.002 deg/sqrt(h), gyro bias 0.005 deg/h, accel bias 0.025 mg";
    m.gyro_noise = 0.002 * kDegPerSqrtHour;
    m.accel_noise = 0.002 / 60.0;
    m.gyro_bias_rw = 0.0005 * kDegPerHour / 60.0;
    m.accel_bias_rw = 0.001 * kMg / 60.0;
    m.gyro_bias_sigma = 0.005 * kDegPerHour;
    m.accel_bias_sigma = 0.025 * kMg;
    r.gyro_scale_sigma = 5e-6;
    r.accel_scale_sigma = 100e-6;
    r.gyro_misalignment_sigma = r.accel_misalignment_sigma = 5e-6;
    r.gyro_bias_instability = 0.002 * kDegPerHour;
    r.accel_bias_instability = 0.005 * kMg;
  } else {
    std::ostringstream o;
    o << "unknown IMU grade '" << name << "' (known:";
    for (const auto& n : ImuGradeNames()) o << ' ' << n;
    o << ")";
    throw std::invalid_argument(o.str());
  }
  return g;
}

const std::vector<std::string>& RealisticTermNames() {
  static const std::vector<std::string> names = {
      "scale_factor", "misalignment",     "vertical_coupling", "g_sensitivity",
      "gauss_markov", "bias_instability", "quantization"};
  return names;
}

void SwitchOffRealisticTerm(const std::string& name, RealisticImuParams* r) {
  if (name == "scale_factor") {
    r->gyro_scale_sigma = r->accel_scale_sigma = 0.0;
  } else if (name == "misalignment") {
    r->gyro_misalignment_sigma = r->accel_misalignment_sigma = 0.0;
  } else if (name == "vertical_coupling") {
    r->accel_vertical_coupling_sigma = 0.0;
  } else if (name == "g_sensitivity") {
    r->gyro_g_sensitivity_sigma = 0.0;
  } else if (name == "gauss_markov") {
    r->gyro_bias_gm.sigma = r->accel_bias_gm.sigma = 0.0;
  } else if (name == "bias_instability") {
    r->gyro_bias_instability = r->accel_bias_instability = 0.0;
  } else if (name == "quantization") {
    r->gyro_quantization = r->accel_quantization = 0.0;
  } else {
    std::string known;
    for (const std::string& n : RealisticTermNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown realistic term '" + name + "' (known: " + known + ")");
  }
}

std::string RealisticImuParams::Validate() const {
  const double all[] = {gyro_scale_sigma,
                        accel_scale_sigma,
                        gyro_misalignment_sigma,
                        accel_misalignment_sigma,
                        accel_vertical_coupling_sigma,
                        gyro_g_sensitivity_sigma,
                        gyro_bias_gm.sigma,
                        accel_bias_gm.sigma,
                        gyro_bias_instability,
                        accel_bias_instability,
                        gyro_quantization,
                        accel_quantization};
  for (double x : all)
    if (!FiniteNonNegative(x)) return "realistic IMU parameters must be finite and >= 0";
  if (!(gyro_bias_gm.tau > 0.0) || !(accel_bias_gm.tau > 0.0))
    return "Gauss-Markov tau must be > 0";
  if (!(flicker_tau_min > 0.0) || !(flicker_tau_max > flicker_tau_min))
    return "flicker taus: 0 < min < max";
  return {};
}

double GaussMarkovAllanVariance(double sigma, double tau, double T) {
  const double q = 2.0 * sigma * sigma / tau;
  const double x = T / tau;
  return q * tau * tau / T * (1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x));
}

double StatedBiasInstability(double B, const GaussMarkovParams& gm) {
  if (!(gm.sigma > 0.0)) return B;
  // The peak of the Gauss-Markov Allan deviation, 0.6174 sigma at T = 1.894 tau: golden-section
  // search in x = T / tau (the curve has one maximum), for unit sigma and tau.
  double a = 0.5, b = 8.0;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 60; ++i) {
    const double x1 = b - r * (b - a), x2 = a + r * (b - a);
    if (GaussMarkovAllanVariance(1.0, 1.0, x1) > GaussMarkovAllanVariance(1.0, 1.0, x2))
      b = x2;
    else
      a = x1;
  }
  const double peak = std::sqrt(GaussMarkovAllanVariance(1.0, 1.0, 0.5 * (a + b)));
  return std::hypot(B, gm.sigma * peak / 0.664);
}

FlickerBias::FlickerBias(double B, double tau_min, double tau_max) {
  if (!(B > 0.0)) return;
  for (double t = tau_min; t <= tau_max * 1.0001; t *= std::sqrt(10.0)) tau_.push_back(t);
  // Mean Allan deviation over the band for unit sigma, on a log grid.
  double mean = 0.0;
  int n = 0;
  for (double T = 2.0 * tau_min; T <= 0.5 * tau_max; T *= 1.2, ++n) {
    double v = 0.0;
    for (double t : tau_) v += GaussMarkovAllanVariance(1.0, t, T);
    mean += std::sqrt(v);
  }
  mean /= std::max(n, 1);
  sigma_ = 0.664 * B / mean;
  x_.assign(tau_.size(), Eigen::Vector3d::Zero());
}

void FlickerBias::Start(Rng* rng) {
  value_.setZero();
  for (auto& x : x_) {
    x = sigma_ * rng->Normal3();
    value_ += x;
  }
}

Eigen::Vector3d FlickerBias::Step(double dt, Rng* rng) {
  value_.setZero();
  for (std::size_t j = 0; j < x_.size(); ++j) {
    const double a = std::exp(-dt / tau_[j]);
    x_[j] = a * x_[j] + (sigma_ * std::sqrt(1.0 - a * a)) * rng->Normal3();
    value_ += x_[j];
  }
  return value_;
}

double FlickerBias::AllanDeviation(double T) const {
  double v = 0.0;
  for (double t : tau_) v += GaussMarkovAllanVariance(sigma_, t, T);
  return std::sqrt(v);
}

namespace {

Eigen::Matrix3d OffDiagonal(double sigma, Rng* rng) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) N(i, j) = sigma * rng->Normal();
  return N;
}

Eigen::Vector3d GaussMarkovStep(const GaussMarkovParams& p, double dt, const Eigen::Vector3d& x,
                                Rng* rng) {
  if (p.sigma == 0.0) return Eigen::Vector3d::Zero();
  const double a = std::exp(-dt / p.tau);
  return a * x + (p.sigma * std::sqrt(1.0 - a * a)) * rng->Normal3();
}

// Quantizes an increment to its LSB, carrying the remainder so no increment is lost.
Eigen::Vector3d Quantize(const Eigen::Vector3d& inc, double lsb, Eigen::Vector3d* residual) {
  if (lsb <= 0.0) return inc;
  const Eigen::Vector3d total = inc + *residual;
  const Eigen::Vector3d q = (total / lsb).array().round().matrix() * lsb;
  *residual = total - q;
  return q;
}

}  // namespace

RealisticImuErrors::RealisticImuErrors(const ImuNoiseParams& base, const RealisticImuParams& r,
                                       double dt, std::uint64_t seed)
    : p_(base), r_(r), dt_(dt), rng_(seed) {
  if (const std::string e = base.Validate(); !e.empty())
    throw std::invalid_argument("IMU noise parameters: " + e);
  if (const std::string e = r.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (!(dt > 0.0)) throw std::invalid_argument("IMU interval must be > 0 s");
  // Draw order is part of the data set's definition: keep it.
  b_g_ = p_.gyro_bias_sigma * rng_.Normal3();
  b_a_ = p_.accel_bias_sigma * rng_.Normal3();
  gyro_scale = r_.gyro_scale_sigma * rng_.Normal3();
  accel_scale = r_.accel_scale_sigma * rng_.Normal3();
  gyro_misalignment = OffDiagonal(r_.gyro_misalignment_sigma, &rng_);
  accel_misalignment = OffDiagonal(r_.accel_misalignment_sigma, &rng_);
  accel_vertical_coupling = r_.accel_vertical_coupling_sigma * rng_.Normal3();
  accel_vertical_coupling(2) = 0.0;
  gyro_g_sensitivity =
      r_.gyro_g_sensitivity_sigma * Eigen::Matrix3d::NullaryExpr([&] { return rng_.Normal(); });
  gm_g_ = r_.gyro_bias_gm.sigma * rng_.Normal3();
  gm_a_ = r_.accel_bias_gm.sigma * rng_.Normal3();
  flicker_g_ = FlickerBias(r_.gyro_bias_instability, r_.flicker_tau_min, r_.flicker_tau_max);
  flicker_a_ = FlickerBias(r_.accel_bias_instability, r_.flicker_tau_min, r_.flicker_tau_max);
  flicker_g_.Start(&rng_);
  flicker_a_.Start(&rng_);
}

Eigen::Vector3d RealisticImuErrors::gyro_bias() const { return b_g_ + gm_g_ + flicker_g_.value(); }
Eigen::Vector3d RealisticImuErrors::accel_bias() const { return b_a_ + gm_a_ + flicker_a_.value(); }

ImuSample RealisticImuErrors::Apply(const ImuSample& perfect) {
  const double sq = std::sqrt(dt_);
  b_g_ += (p_.gyro_bias_rw * sq) * rng_.Normal3();
  b_a_ += (p_.accel_bias_rw * sq) * rng_.Normal3();
  gm_g_ = GaussMarkovStep(r_.gyro_bias_gm, dt_, gm_g_, &rng_);
  gm_a_ = GaussMarkovStep(r_.accel_bias_gm, dt_, gm_a_, &rng_);
  flicker_g_.Step(dt_, &rng_);
  flicker_a_.Step(dt_, &rng_);
  const Eigen::Vector3d& f = perfect.f_b;
  const Eigen::Vector3d& w = perfect.w_b;
  const Eigen::Vector3d v_g = (p_.gyro_noise / sq) * rng_.Normal3();
  const Eigen::Vector3d v_a = (p_.accel_noise / sq) * rng_.Normal3();
  ImuSample m = perfect;
  // f_meas = (I + dK_a) (f + N_a f + k_c f_z + b_a + v_a); w_meas = (I + dK_g) (w + S_g f + b_g +
  // v_g)
  m.f_b = (Eigen::Vector3d::Ones() + accel_scale)
              .cwiseProduct(f + accel_misalignment * f + accel_vertical_coupling * f(2) +
                            accel_bias() + v_a);
  m.w_b = (Eigen::Vector3d::Ones() + gyro_scale)
              .cwiseProduct(w + gyro_g_sensitivity * f + gyro_bias() + v_g);
  if (r_.gyro_quantization > 0.0)
    m.w_b = Quantize(m.w_b * dt_, r_.gyro_quantization, &q_res_theta_) / dt_;
  if (r_.accel_quantization > 0.0)
    m.f_b = Quantize(m.f_b * dt_, r_.accel_quantization, &q_res_v_) / dt_;
  return m;
}

std::string ImuFaultSpec::Validate() const {
  if (!std::isfinite(start) || !(duration > 0.0) || !std::isfinite(duration))
    return std::string("imu fault ") + TypeName(type) + ": needs start_s and duration_s > 0";
  if (type != Type::kGap && (axis < 0 || axis > 5))
    return std::string("imu fault ") + TypeName(type) + ": needs an axis (gyro_x .. accel_z)";
  if (type == Type::kGap && axis != -1) return "imu fault gap: takes no axis";
  if (type == Type::kSaturation && (!(range > 0.0) || !std::isfinite(range)))
    return "imu fault saturation: needs range > 0 (rad/s or m/s^2)";
  if (type != Type::kSaturation && range != 0.0)
    return std::string("imu fault ") + TypeName(type) + ": takes no range";
  return {};
}

const char* ImuFaultSpec::TypeName(Type t) {
  switch (t) {
    case Type::kGap:
      return "gap";
    case Type::kSaturation:
      return "saturation";
    case Type::kStuck:
      return "stuck";
  }
  return "?";
}

ImuFaultSpec::Type ParseImuFaultType(const std::string& name) {
  for (const auto t :
       {ImuFaultSpec::Type::kGap, ImuFaultSpec::Type::kSaturation, ImuFaultSpec::Type::kStuck})
    if (name == ImuFaultSpec::TypeName(t)) return t;
  throw std::invalid_argument("expected gap, saturation or stuck, got '" + name + "'");
}

int ParseImuAxis(const std::string& name) {
  const char* const names[] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
  for (int a = 0; a < 6; ++a)
    if (name == names[a]) return a;
  throw std::invalid_argument(
      "expected an axis gyro_x, gyro_y, gyro_z, accel_x, accel_y or "
      "accel_z, got '" +
      name + "'");
}

std::string GnssErrorParams::Validate() const {
  for (int i = 0; i < 3; ++i)
    if (!FiniteNonNegative(gm_sigma_pos(i)) || !FiniteNonNegative(gm_sigma_vel(i)))
      return "gnss Gauss-Markov sigmas must be finite and >= 0";
  if (!(gm_tau_pos > 0.0) || !(gm_tau_vel > 0.0)) return "gnss Gauss-Markov tau must be > 0 s";
  if (!(outlier_probability >= 0.0 && outlier_probability <= 1.0))
    return "gnss outlier probability must be in [0, 1]";
  if (!FiniteNonNegative(outlier_size)) return "gnss outlier size must be >= 0";
  if (!FiniteNonNegative(outlier_range_min) || !FiniteNonNegative(outlier_range_max) ||
      outlier_range_min > outlier_range_max)
    return "gnss outlier range must be [min, max] with 0 <= min <= max (m)";
  if (outlier_size > 0.0 && outlier_range_max > 0.0)
    return "gnss outliers: give outlier_size_m (Gaussian) or outlier_range_m (uniform length), "
           "not both";
  if (!FiniteNonNegative(latency) || latency > 1.0) return "gnss latency must be in [0, 1] s";
  for (const auto& o : outages)
    if (!(o.second > o.first) || !std::isfinite(o.first) || !std::isfinite(o.second))
      return "gnss outage windows need start < end";
  return {};
}

CalibrationImuErrors::CalibrationImuErrors(const ImuNoiseParams& base, const RealisticImuParams& r,
                                           double dt, std::uint64_t seed)
    : p_(base), dt_(dt), rng_(seed) {
  if (const std::string e = base.Validate(); !e.empty())
    throw std::invalid_argument("IMU noise parameters: " + e);
  if (const std::string e = r.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (!(dt > 0.0)) throw std::invalid_argument("IMU interval must be > 0 s");
  // Draw order is part of the data set's definition: keep it.
  b_g_ = p_.gyro_bias_sigma * rng_.Normal3();
  b_a_ = p_.accel_bias_sigma * rng_.Normal3();
  gyro_scale = r.gyro_scale_sigma * rng_.Normal3();
  accel_scale = r.accel_scale_sigma * rng_.Normal3();
  gyro_misalignment = OffDiagonal(r.gyro_misalignment_sigma, &rng_);
  accel_misalignment = OffDiagonal(r.accel_misalignment_sigma, &rng_);
  gyro_g_sensitivity =
      r.gyro_g_sensitivity_sigma * Eigen::Matrix3d::NullaryExpr([&] { return rng_.Normal(); });
}

ImuSample CalibrationImuErrors::Apply(const ImuSample& perfect) {
  const double sq = std::sqrt(dt_);
  b_g_ += (p_.gyro_bias_rw * sq) * rng_.Normal3();
  b_a_ += (p_.accel_bias_rw * sq) * rng_.Normal3();
  const Eigen::Vector3d& f = perfect.f_b;
  const Eigen::Vector3d& w = perfect.w_b;
  const Eigen::Vector3d v_g = (p_.gyro_noise / sq) * rng_.Normal3();
  const Eigen::Vector3d v_a = (p_.accel_noise / sq) * rng_.Normal3();
  ImuSample m = perfect;
  const Eigen::Vector3d one = Eigen::Vector3d::Ones();
  m.f_b = (one + accel_scale).cwiseProduct(f + accel_misalignment * f + b_a_) + v_a;
  m.w_b =
      (one + gyro_scale).cwiseProduct(w + gyro_misalignment * w + gyro_g_sensitivity * f + b_g_) +
      v_g;
  return m;
}

MatchedImuErrors::MatchedImuErrors(const ImuNoiseParams& p, double dt, std::uint64_t seed)
    : p_(p), dt_(dt), rng_(seed) {
  const std::string err = p.Validate();
  if (!err.empty()) throw std::invalid_argument("IMU noise parameters: " + err);
  if (!(dt > 0.0)) throw std::invalid_argument("IMU interval must be > 0 s");
  b_g_ = p_.gyro_bias_sigma * rng_.Normal3();
  b_a_ = p_.accel_bias_sigma * rng_.Normal3();
}

ImuSample MatchedImuErrors::Apply(const ImuSample& perfect) {
  const double sq = std::sqrt(dt_);
  b_g_ += (p_.gyro_bias_rw * sq) * rng_.Normal3();
  b_a_ += (p_.accel_bias_rw * sq) * rng_.Normal3();
  ImuSample m = perfect;
  m.w_b += b_g_ + (p_.gyro_noise / sq) * rng_.Normal3();
  m.f_b += b_a_ + (p_.accel_noise / sq) * rng_.Normal3();
  return m;
}

}  // namespace seanav::sim
