#include "seanav/core/noise.h"

#include <cmath>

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

}  // namespace seanav
