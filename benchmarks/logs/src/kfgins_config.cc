// KF-GINS's configuration file into KfGinsFiles and KfGinsOptions (logs/kfgins.h).
#include <algorithm>
#include <cmath>

#include "seanav/core/csv.h"
#include "seanav/internal/yaml_reader.h"
#include "seanav/logs/kfgins.h"

namespace seanav::logs {

namespace {

using Reader = seanav::internal::YamlReader<DataError>;

// A list of 3 numbers (per axis), or one number for all three.
Eigen::Vector3d Axes(const Reader& r, const YAML::Node& map, const std::string& key,
                     const Eigen::Vector3d& def) {
  const YAML::Node n = map[key];
  if (!n) return def;
  if (n.IsScalar()) return Eigen::Vector3d::Constant(r.ToNumber(n, key));
  return r.Vec3(map, key, "kf-gins");
}

}  // namespace

KfGinsConfig ReadKfGinsConfig(const std::string& path, const std::string& truth_nav) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw DataError(path + ": cannot open the KF-GINS configuration file");
  } catch (const YAML::Exception& e) {
    throw DataError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const Reader r(path);
  r.Keys(y, "kf-gins",
         {"imupath",      "gnsspath",     "outputpath", "imudatalen", "imudatarate", "starttime",
          "endtime",      "initpos",      "initvel",    "initatt",    "initgyrbias", "initaccbias",
          "initgyrscale", "initaccscale", "initposstd", "initvelstd", "initattstd",  "initbgstd",
          "initbastd",    "initsgstd",    "initsastd",  "imunoise",   "antlever"});
  KfGinsConfig c;
  c.files.imu = r.String(y, "imupath", "kf-gins");
  c.files.gnss = r.String(y, "gnsspath", "kf-gins");
  c.files.nav = truth_nav;
  KfGinsOptions& o = c.options;
  if (y["imudatalen"]) {
    const double n = r.Number(y, "imudatalen", "kf-gins");
    if (n != 7 && n != 8) r.Fail(y["imudatalen"], "imudatalen: expected 7 or 8 (columns)");
  }
  o.imu.rate_hz = r.Number(y, "imudatarate", "kf-gins", o.imu.rate_hz);
  o.start_sow_s = r.Number(y, "starttime", "kf-gins", -1.0);
  o.end_sow_s = r.Number(y, "endtime", "kf-gins", -1.0);
  o.initial_from_truth = false;
  o.initial_pos_deg_deg_m = r.Vec3(y, "initpos", "kf-gins");
  o.initial_vel_n_m_s = r.Vec3(y, "initvel", "kf-gins");
  o.initial_rpy_deg = r.Vec3(y, "initatt", "kf-gins");
  o.initial_gyro_bias_deg_h = Axes(r, y, "initgyrbias", Eigen::Vector3d::Zero());
  o.initial_accel_bias_mgal = Axes(r, y, "initaccbias", Eigen::Vector3d::Zero());
  for (const char* k : {"initgyrscale", "initaccscale", "initsgstd", "initsastd"})
    if (y[k] && !Axes(r, y, k, Eigen::Vector3d::Zero()).isZero())
      r.Fail(y[k], std::string(k) +
                       ": initial scale-factor errors and their sigmas are not states in seanav "
                       "yet (give 0, or leave the key out)");
  o.initial_sigma_pos_m = Axes(r, y, "initposstd", o.initial_sigma_pos_m);
  o.initial_sigma_vel_m_s = Axes(r, y, "initvelstd", o.initial_sigma_vel_m_s);
  o.initial_sigma_att_deg = Axes(r, y, "initattstd", o.initial_sigma_att_deg);
  o.initial_sigma_gyro_bias_deg_h = Axes(r, y, "initbgstd", Eigen::Vector3d::Zero()).maxCoeff();
  o.initial_sigma_accel_bias_mgal = Axes(r, y, "initbastd", Eigen::Vector3d::Zero()).maxCoeff();
  const YAML::Node n = r.Get(y, "imunoise", "kf-gins");
  r.Keys(n, "imunoise", {"arw", "vrw", "gbstd", "abstd", "gsstd", "asstd", "corrtime"});
  auto largest = [&](const char* key, double* out, bool required) {
    if (!n[key]) {
      if (required) r.Fail(n, std::string("imunoise: missing '") + key + "'");
      return;
    }
    const Eigen::Vector3d v = Axes(r, n, key, Eigen::Vector3d::Zero());
    *out = v.maxCoeff();
    if (v.minCoeff() != v.maxCoeff())
      c.notes.push_back(std::string("imunoise.") + key + ": the axes differ; the largest, " +
                        FormatDouble(*out) + ", is used for all three");
  };
  largest("arw", &o.arw_deg_sqrt_h, true);
  largest("vrw", &o.vrw_m_s_sqrt_h, true);
  largest("gbstd", &o.gyro_bias_std_deg_h, true);
  largest("abstd", &o.accel_bias_std_mgal, true);
  largest("gsstd", &o.gyro_scale_std_ppm, false);
  largest("asstd", &o.accel_scale_std_ppm, false);
  o.bias_corr_time_h = r.Number(n, "corrtime", "imunoise", o.bias_corr_time_h);
  o.lever_arm_b_m = r.Vec3(y, "antlever", "kf-gins", Eigen::Vector3d::Zero());
  if (const std::string e = o.Validate(); !e.empty()) r.Fail(y, "kf-gins: " + e);
  return c;
}

}  // namespace seanav::logs
