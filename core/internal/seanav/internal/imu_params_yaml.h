// Internal (not installed): the YAML keys of the IMU's noise model (ImuNoiseParams) and of its
// unmodelled errors (ImuUnmodelledErrors), one table each for every file that holds them:
// dataset.yaml's `imu` record (written and read, core/src/dataset.cc) and an import config's
// `imu.noise` and `imu.unmodelled` (read, benchmarks/logs/src/import.cc). The units are in the
// key names (docs/dataset_format.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <string>

#include "seanav/core/noise.h"
#include "seanav/internal/yaml_reader.h"

namespace seanav::internal {

template <typename Params>
struct ImuParamKey {
  const char* key;
  double Params::*member;
};

/// The six noise keys, each required where the noise is read.
inline constexpr std::array<ImuParamKey<ImuNoiseParams>, 6> kImuNoiseKeys{{
    {"gyro_noise_rad_s_sqrt_hz", &ImuNoiseParams::gyro_noise},
    {"accel_noise_m_s2_sqrt_hz", &ImuNoiseParams::accel_noise},
    {"gyro_bias_rw_rad_s2_sqrt_hz", &ImuNoiseParams::gyro_bias_rw},
    {"accel_bias_rw_m_s3_sqrt_hz", &ImuNoiseParams::accel_bias_rw},
    {"gyro_bias_sigma_rad_s", &ImuNoiseParams::gyro_bias_sigma},
    {"accel_bias_sigma_m_s2", &ImuNoiseParams::accel_bias_sigma},
}};

/// The eight keys of an `unmodelled` mapping, each optional (0 where absent).
inline constexpr std::array<ImuParamKey<ImuUnmodelledErrors>, 8> kImuUnmodelledKeys{{
    {"gyro_scale", &ImuUnmodelledErrors::gyro_scale},
    {"accel_scale", &ImuUnmodelledErrors::accel_scale},
    {"gyro_misalignment_rad", &ImuUnmodelledErrors::gyro_misalignment},
    {"accel_misalignment_rad", &ImuUnmodelledErrors::accel_misalignment},
    {"accel_vertical_coupling", &ImuUnmodelledErrors::accel_vertical_coupling},
    {"gyro_g_sensitivity_rad_s_per_m_s2", &ImuUnmodelledErrors::gyro_g_sensitivity},
    {"gyro_bias_instability_rad_s", &ImuUnmodelledErrors::gyro_bias_instability},
    {"accel_bias_instability_m_s2", &ImuUnmodelledErrors::accel_bias_instability},
}};

/// The noise keys added to `keys`: a mapping's allowed keys where the noise shares it with others.
inline std::set<std::string> WithImuNoiseKeys(std::set<std::string> keys) {
  for (const auto& k : kImuNoiseKeys) keys.insert(k.key);
  return keys;
}

/// Writes the six noise keys into `map`, beside what it already holds.
inline void WriteImuNoise(const ImuNoiseParams& p, YAML::Node& map) {
  for (const auto& k : kImuNoiseKeys) map[k.key] = YamlNumber(p.*k.member);
}
/// An `unmodelled` mapping holding all eight keys.
inline YAML::Node ImuUnmodelledNode(const ImuUnmodelledErrors& u) {
  YAML::Node n;
  for (const auto& k : kImuUnmodelledKeys) n[k.key] = YamlNumber(u.*k.member);
  return n;
}

/// The six noise keys of `map`, each required; the caller checks the mapping's other keys (with
/// WithImuNoiseKeys) and validates the result. `where` names the mapping in errors.
template <typename Error>
ImuNoiseParams ReadImuNoise(const YamlReader<Error>& r, const YAML::Node& map,
                            const std::string& where) {
  ImuNoiseParams p;
  for (const auto& k : kImuNoiseKeys) p.*k.member = r.Number(map, k.key, where);
  return p;
}
/// An `unmodelled` mapping: only its eight keys, each optional (0 where absent). The caller
/// validates the result.
template <typename Error>
ImuUnmodelledErrors ReadImuUnmodelled(const YamlReader<Error>& r, const YAML::Node& u,
                                      const std::string& where) {
  std::set<std::string> allowed;
  for (const auto& k : kImuUnmodelledKeys) allowed.insert(k.key);
  r.Keys(u, where, allowed);
  ImuUnmodelledErrors e;
  for (const auto& k : kImuUnmodelledKeys) e.*k.member = r.Number(u, k.key, where, 0.0);
  return e;
}

}  // namespace seanav::internal
