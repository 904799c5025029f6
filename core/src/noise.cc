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

}  // namespace seanav
