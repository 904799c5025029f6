#include "seanav/core/sensors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "seanav/core/earth.h"

namespace seanav {
namespace {

constexpr double kDegPerHour = earth::kDegToRad / 3600.0;      // deg/h -> rad/s
constexpr double kDegPerSqrtHour = earth::kDegToRad / 60.0;    // deg/sqrt(h) -> rad/sqrt(s)
constexpr double kMg = 9.80665e-3;                             // milli-g -> m/s^2

bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string ImuNoiseParams::Validate() const {
  const double all[] = {gyro_noise, accel_noise, gyro_bias_rw, accel_bias_rw, gyro_bias_sigma,
                        accel_bias_sigma};
  const char* names[] = {"gyro_noise", "accel_noise", "gyro_bias_rw", "accel_bias_rw",
                         "gyro_bias_sigma", "accel_bias_sigma"};
  for (int i = 0; i < 6; ++i)
    if (!FiniteNonNegative(all[i])) return std::string(names[i]) + " must be finite and >= 0";
  return {};
}

std::vector<std::string> ImuGradeNames() { return {"perfect", "industrial"}; }

ImuGrade ImuGradePreset(const std::string& name) {
  ImuGrade g;
  g.name = name;
  if (name == "perfect") {
    g.description = "no errors at all (round-trip tests)";
  } else if (name == "industrial") {
    // Industrial-grade MEMS IMU, mid-range of the figures in Groves (2013) Table 4.1 and of
    // datasheets of this class (e.g. ADIS16495/16497, Xsens MTi-600 series): ARW 0.1-0.3
    // deg/sqrt(h), VRW about 0.1 m/s/sqrt(h), in-run bias stability 2-10 deg/h, accel bias
    // 0.1-2 mg. The model-matched form keeps white noise, a random-walk bias and a turn-on bias.
    g.description = "industrial MEMS: ARW 0.15 deg/sqrt(h), VRW 0.1 m/s/sqrt(h), gyro bias 10 deg/h, "
                    "accel bias 1 mg";
    g.matched.gyro_noise = 0.15 * kDegPerSqrtHour;      // 4.36e-5 rad/sqrt(s)
    g.matched.accel_noise = 0.1 / 60.0;                 // 1.67e-3 m/s/sqrt(s)
    g.matched.gyro_bias_rw = 2.0 * kDegPerHour / 60.0;  // 2 deg/h per sqrt(h) = 1.62e-7 rad/s/sqrt(s)
    g.matched.accel_bias_rw = 0.1 * kMg / 60.0;         // 0.1 mg per sqrt(h) = 1.63e-5 m/s^2/sqrt(s)
    g.matched.gyro_bias_sigma = 10.0 * kDegPerHour;     // 4.85e-5 rad/s
    g.matched.accel_bias_sigma = 1.0 * kMg;             // 9.81e-3 m/s^2
  } else {
    std::ostringstream o;
    o << "unknown IMU grade '" << name << "' (known:";
    for (const auto& n : ImuGradeNames()) o << ' ' << n;
    o << ")";
    throw std::invalid_argument(o.str());
  }
  return g;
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

std::string GnssParams::Validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "gnss rate must be > 0 Hz";
  if (!(time_offset >= 0.0) || !(time_offset < 1.0 / rate_hz))
    return "gnss time offset must be in [0, 1/rate)";
  if (!lever_arm_b.allFinite()) return "gnss lever arm must be finite";
  for (int i = 0; i < 3; ++i) {
    if (!(sigma_pos(i) > 0.0) || !std::isfinite(sigma_pos(i))) return "gnss position sigmas must be finite and > 0";
    if (!(sigma_vel(i) > 0.0) || !std::isfinite(sigma_vel(i))) return "gnss velocity sigmas must be finite and > 0";
  }
  return {};
}

}  // namespace seanav
