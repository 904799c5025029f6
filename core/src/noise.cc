#include "seanav/core/noise.h"

#include <cmath>

#include "seanav/core/error_state.h"

namespace seanav {

std::string ImuNoiseParams::Validate() const {
  const double all[] = {gyro_noise,    accel_noise,     gyro_bias_rw,
                        accel_bias_rw, gyro_bias_sigma, accel_bias_sigma};
  const char* names[] = {"gyro_noise",    "accel_noise",     "gyro_bias_rw",
                         "accel_bias_rw", "gyro_bias_sigma", "accel_bias_sigma"};
  for (int i = 0; i < 6; ++i)
    if (!(std::isfinite(all[i]) && all[i] >= 0.0))
      return std::string(names[i]) + " must be finite and >= 0";
  return {};
}

namespace {
const char* const kUnmodelledNames[] = {"gyro_scale",
                                        "accel_scale",
                                        "gyro_misalignment",
                                        "accel_misalignment",
                                        "accel_vertical_coupling",
                                        "gyro_g_sensitivity",
                                        "gyro_bias_instability",
                                        "accel_bias_instability"};
}  // namespace

bool ImuUnmodelledErrors::IsZero() const {
  return gyro_scale == 0.0 && accel_scale == 0.0 && gyro_misalignment == 0.0 &&
         accel_misalignment == 0.0 && accel_vertical_coupling == 0.0 && gyro_g_sensitivity == 0.0 &&
         gyro_bias_instability == 0.0 && accel_bias_instability == 0.0;
}

std::string ImuUnmodelledErrors::Validate() const {
  const double all[] = {gyro_scale,
                        accel_scale,
                        gyro_misalignment,
                        accel_misalignment,
                        accel_vertical_coupling,
                        gyro_g_sensitivity,
                        gyro_bias_instability,
                        accel_bias_instability};
  for (int i = 0; i < 8; ++i)
    if (!(std::isfinite(all[i]) && all[i] >= 0.0))
      return std::string(kUnmodelledNames[i]) + " must be finite and >= 0";
  return {};
}

void UnmodelledImuNoise(const ImuUnmodelledErrors& u, const Eigen::Vector3d& w_b,
                        const Eigen::Vector3d& a_b, double correlation_time,
                        Eigen::Vector3d* gyro_q, Eigen::Vector3d* accel_q) {
  const Eigen::Vector3d w2 = w_b.cwiseAbs2(), a2 = a_b.cwiseAbs2();
  Eigen::Vector3d vg, va;
  for (int i = 0; i < 3; ++i) {
    vg(i) = u.gyro_scale * u.gyro_scale * w2(i) +
            u.gyro_misalignment * u.gyro_misalignment * (w2.sum() - w2(i)) +
            u.gyro_g_sensitivity * u.gyro_g_sensitivity * a2.sum();
    va(i) = u.accel_scale * u.accel_scale * a2(i) +
            u.accel_misalignment * u.accel_misalignment * (a2.sum() - a2(i)) +
            (i < 2 ? u.accel_vertical_coupling * u.accel_vertical_coupling * a2(2) : 0.0);
  }
  *gyro_q = correlation_time * vg;
  *accel_q = correlation_time * va;
}

void UnmodelledBiasPrior(const ImuUnmodelledErrors& u, double g,
                         Eigen::Matrix<double, 15, 15>* P0) {
  const double g2 = g * g;
  for (int i = 0; i < 3; ++i)
    (*P0)(kBg + i, kBg + i) += u.gyro_g_sensitivity * u.gyro_g_sensitivity * g2;
  for (int i = 0; i < 2; ++i)
    (*P0)(kBa + i, kBa + i) += (u.accel_misalignment * u.accel_misalignment +
                                u.accel_vertical_coupling * u.accel_vertical_coupling) *
                               g2;
  (*P0)(kBa + 2, kBa + 2) += u.accel_scale * u.accel_scale * g2;
}

}  // namespace seanav
