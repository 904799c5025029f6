#include "seanav/sim/provenance.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "seanav/core/csv.h"
#include "seanav/core/error_state.h"
#include "seanav/core/imu_faults.h"
#include "seanav/internal/yaml_reader.h"

namespace seanav::sim {
namespace {

using internal::YamlMatrix3;
using internal::YamlNumber;
using internal::YamlVec3;

std::string Text(const YAML::Node& n) {
  YAML::Emitter em;
  em << n;
  return em.c_str();
}

using In = internal::YamlReader<DataError>;

}  // namespace

void RecordProvenance(const Provenance& p, DatasetInfo* info) {
  info->records.clear();
  const GnssErrorParams& ge = p.gnss;
  if (p.has_gnss_errors && (!ge.gm_sigma_pos.isZero() || !ge.gm_sigma_vel.isZero() ||
                            ge.outlier_probability > 0 || ge.latency > 0 || !ge.outages.empty())) {
    YAML::Node e;
    e["gm_sigma_pos_m"] = YamlVec3(ge.gm_sigma_pos);
    e["gm_tau_pos_s"] = YamlNumber(ge.gm_tau_pos);
    e["gm_sigma_vel_m_s"] = YamlVec3(ge.gm_sigma_vel);
    e["gm_tau_vel_s"] = YamlNumber(ge.gm_tau_vel);
    e["outlier_probability"] = YamlNumber(ge.outlier_probability);
    e["outlier_size_m"] = YamlNumber(ge.outlier_size);
    if (ge.outlier_range_max > 0.0) {
      YAML::Node range(YAML::NodeType::Sequence);
      range.push_back(FormatDouble(ge.outlier_range_min));
      range.push_back(FormatDouble(ge.outlier_range_max));
      range.SetStyle(YAML::EmitterStyle::Flow);
      e["outlier_range_m"] = range;
    }
    e["latency_s"] = YamlNumber(ge.latency);
    YAML::Node o(YAML::NodeType::Sequence);
    for (const auto& w : ge.outages) {
      YAML::Node pair(YAML::NodeType::Sequence);
      pair.push_back(FormatDouble(w.first));
      pair.push_back(FormatDouble(w.second));
      pair.SetStyle(YAML::EmitterStyle::Flow);
      o.push_back(pair);
    }
    e["outages_s"] = o;
    info->records.push_back({"gnss.errors", Text(e), 0});
  }
  if (!p.imu_faults.empty()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const ImuFaultSpec& f : p.imu_faults) {
      YAML::Node e;
      e["type"] = ImuFaultSpec::TypeName(f.type);
      if (f.axis >= 0) e["axis"] = ImuAxisName(f.axis);
      e["start_s"] = YamlNumber(f.start);
      e["duration_s"] = YamlNumber(f.duration);
      if (f.type == ImuFaultSpec::Type::kSaturation) e["range"] = YamlNumber(f.range);
      e.SetStyle(YAML::EmitterStyle::Flow);
      list.push_back(e);
    }
    info->records.push_back({"imu_faults", Text(list), 0});
  }
  if (p.has_realistic_imu) {
    const RealisticImuParams& r = p.imu;
    YAML::Node re;
    re["gyro_scale_sigma"] = YamlNumber(r.gyro_scale_sigma);
    re["accel_scale_sigma"] = YamlNumber(r.accel_scale_sigma);
    re["gyro_misalignment_sigma_rad"] = YamlNumber(r.gyro_misalignment_sigma);
    re["accel_misalignment_sigma_rad"] = YamlNumber(r.accel_misalignment_sigma);
    re["accel_vertical_coupling_sigma"] = YamlNumber(r.accel_vertical_coupling_sigma);
    re["gyro_g_sensitivity_sigma_rad_s_per_m_s2"] = YamlNumber(r.gyro_g_sensitivity_sigma);
    re["gyro_bias_gm_sigma_rad_s"] = YamlNumber(r.gyro_bias_gm.sigma);
    re["gyro_bias_gm_tau_s"] = YamlNumber(r.gyro_bias_gm.tau);
    re["accel_bias_gm_sigma_m_s2"] = YamlNumber(r.accel_bias_gm.sigma);
    re["accel_bias_gm_tau_s"] = YamlNumber(r.accel_bias_gm.tau);
    re["gyro_bias_instability_rad_s"] = YamlNumber(r.gyro_bias_instability);
    re["accel_bias_instability_m_s2"] = YamlNumber(r.accel_bias_instability);
    re["flicker_tau_min_s"] = YamlNumber(r.flicker_tau_min);
    re["flicker_tau_max_s"] = YamlNumber(r.flicker_tau_max);
    re["gyro_quantization_rad"] = YamlNumber(r.gyro_quantization);
    re["accel_quantization_m_s"] = YamlNumber(r.accel_quantization);
    const DrawnImuErrors& dr = p.drawn;
    re["drawn"]["gyro_scale"] = YamlVec3(dr.gyro_scale);
    re["drawn"]["accel_scale"] = YamlVec3(dr.accel_scale);
    re["drawn"]["gyro_misalignment_rad"] = YamlMatrix3(dr.gyro_misalignment);
    re["drawn"]["accel_misalignment_rad"] = YamlMatrix3(dr.accel_misalignment);
    re["drawn"]["accel_vertical_coupling"] = YamlVec3(dr.accel_vertical_coupling);
    re["drawn"]["gyro_g_sensitivity_rad_s_per_m_s2"] = YamlMatrix3(dr.gyro_g_sensitivity);
    info->records.push_back({"imu_realistic", Text(re), 0});
  }
}

Provenance ReadProvenance(const DatasetInfo& info) {
  Provenance p;
  const std::string file = info.source.empty() ? std::string("dataset.yaml") : info.source;
  for (const DatasetRecord& rec : info.records) {
    // The importer's record of a real log (logs/import.h) is not the simulator's to read.
    if (rec.path == "import") continue;
    // yaml-cpp counts the record's lines from 0; the record's first line is rec.line.
    const In in(file, rec.line > 0 ? rec.line - 1 : 0);
    YAML::Node n;
    try {
      n = YAML::Load(rec.yaml);
    } catch (const YAML::Exception& e) {
      in.Fail(std::string(rec.path) + ": not valid YAML: " + e.what());
    }
    if (rec.path == "gnss.errors") {
      p.has_gnss_errors = true;
      GnssErrorParams& ge = p.gnss;
      const std::string w = "gnss.errors";
      ge.gm_sigma_pos = in.Vec3(n, "gm_sigma_pos_m", w);
      ge.gm_tau_pos = in.Number(n, "gm_tau_pos_s", w);
      ge.gm_sigma_vel = in.Vec3(n, "gm_sigma_vel_m_s", w);
      ge.gm_tau_vel = in.Number(n, "gm_tau_vel_s", w);
      ge.outlier_probability = in.Number(n, "outlier_probability", w);
      ge.outlier_size = in.Number(n, "outlier_size_m", w);
      // Written only when the outliers' length is uniform in a range (data sets before it have
      // none).
      if (const YAML::Node range = n["outlier_range_m"]) {
        if (!range.IsSequence() || range.size() != 2)
          in.Fail(range, w + ".outlier_range_m: expected [min, max] (m)");
        ge.outlier_range_min = in.ToNumber(range[0], w + ".outlier_range_m");
        ge.outlier_range_max = in.ToNumber(range[1], w + ".outlier_range_m");
      }
      ge.latency = in.Number(n, "latency_s", w);
      const YAML::Node outages = in.Get(n, "outages_s", w);
      if (!outages.IsSequence()) in.Fail(outages, w + ".outages_s: expected a list");
      for (std::size_t k = 0; k < outages.size(); ++k) {
        if (!outages[k].IsSequence() || outages[k].size() != 2)
          in.Fail(outages[k], w + ".outages_s: expected [start, end]");
        ge.outages.emplace_back(in.ToNumber(outages[k][0], w + ".outages_s"),
                                in.ToNumber(outages[k][1], w + ".outages_s"));
      }
      if (const std::string err = ge.Validate(); !err.empty()) in.Fail(n, w + ": " + err);
    } else if (rec.path == "imu_realistic") {
      p.has_realistic_imu = true;
      RealisticImuParams& r = p.imu;
      const std::string w = "imu_realistic";
      r.gyro_scale_sigma = in.Number(n, "gyro_scale_sigma", w);
      r.accel_scale_sigma = in.Number(n, "accel_scale_sigma", w);
      r.gyro_misalignment_sigma = in.Number(n, "gyro_misalignment_sigma_rad", w);
      r.accel_misalignment_sigma = in.Number(n, "accel_misalignment_sigma_rad", w);
      r.accel_vertical_coupling_sigma = in.Number(n, "accel_vertical_coupling_sigma", w);
      r.gyro_g_sensitivity_sigma = in.Number(n, "gyro_g_sensitivity_sigma_rad_s_per_m_s2", w);
      r.gyro_bias_gm = {in.Number(n, "gyro_bias_gm_sigma_rad_s", w),
                        in.Number(n, "gyro_bias_gm_tau_s", w)};
      r.accel_bias_gm = {in.Number(n, "accel_bias_gm_sigma_m_s2", w),
                         in.Number(n, "accel_bias_gm_tau_s", w)};
      r.gyro_bias_instability = in.Number(n, "gyro_bias_instability_rad_s", w);
      r.accel_bias_instability = in.Number(n, "accel_bias_instability_m_s2", w);
      r.flicker_tau_min = in.Number(n, "flicker_tau_min_s", w);
      r.flicker_tau_max = in.Number(n, "flicker_tau_max_s", w);
      r.gyro_quantization = in.Number(n, "gyro_quantization_rad", w);
      r.accel_quantization = in.Number(n, "accel_quantization_m_s", w);
      if (const std::string err = r.Validate(); !err.empty()) in.Fail(n, w + ": " + err);
      const YAML::Node dr = in.Get(n, "drawn", w);
      const std::string wd = w + ".drawn";
      auto mat = [&](const char* key) {
        const YAML::Node m = in.Get(dr, key, wd);
        if (!m.IsSequence() || m.size() != 9)
          in.Fail(m, wd + "." + key + ": expected 9 numbers (row-major)");
        Eigen::Matrix3d x;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            x(a, b) = in.ToNumber(m[static_cast<std::size_t>(3 * a + b)], wd + "." + key);
        return x;
      };
      DrawnImuErrors& d = p.drawn;
      d.gyro_scale = in.Vec3(dr, "gyro_scale", wd);
      d.accel_scale = in.Vec3(dr, "accel_scale", wd);
      d.gyro_misalignment = mat("gyro_misalignment_rad");
      d.accel_misalignment = mat("accel_misalignment_rad");
      d.accel_vertical_coupling = in.Vec3(dr, "accel_vertical_coupling", wd);
      d.gyro_g_sensitivity = mat("gyro_g_sensitivity_rad_s_per_m_s2");
    } else if (rec.path == "imu_faults") {
      if (!n.IsSequence()) in.Fail(n, "imu_faults: expected a list");
      for (std::size_t k = 0; k < n.size(); ++k) {
        const std::string w = "imu_faults[" + std::to_string(k + 1) + "]";
        ImuFaultSpec f;
        try {
          f.type = ParseImuFaultType(in.String(n[k], "type", w, true));
          if (n[k]["axis"]) f.axis = ParseImuAxis(in.String(n[k], "axis", w, true));
        } catch (const std::invalid_argument& e) {
          in.Fail(n[k], w + ": " + e.what());
        }
        f.start = in.Number(n[k], "start_s", w);
        f.duration = in.Number(n[k], "duration_s", w);
        f.range = in.Number(n[k], "range", w, 0.0);
        if (const std::string err = f.Validate(); !err.empty()) in.Fail(n[k], w + ": " + err);
        p.imu_faults.push_back(f);
      }
    } else {
      in.Fail("unknown record '" + rec.path + "'");
    }
  }
  return p;
}

Eigen::VectorXd DrawnCalibration(const DrawnImuErrors& drawn, const StateLayout& layout) {
  Eigen::VectorXd c(layout.dim() - kErrorStateDim);
  static const int row[6] = {0, 0, 1, 1, 2, 2}, col[6] = {1, 2, 0, 2, 0, 1};
  for (const std::string& name : layout.CalibrationNames()) {
    const int o = layout.Offset(name) - kErrorStateDim;
    if (name == "gyro_scale") {
      c.segment<3>(o) = drawn.gyro_scale;
    } else if (name == "accel_scale") {
      c.segment<3>(o) = drawn.accel_scale;
    } else if (name == "gyro_misalignment" || name == "accel_misalignment") {
      const Eigen::Matrix3d& N =
          name == "gyro_misalignment" ? drawn.gyro_misalignment : drawn.accel_misalignment;
      for (int e = 0; e < 6; ++e) c(o + e) = N(row[e], col[e]);
    } else if (name == "gyro_g_sensitivity") {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c(o + 3 * i + j) = drawn.gyro_g_sensitivity(i, j);
    } else if (name == "lever_arm" || name == "time_offset") {
      // Corrections to what the data set records: the simulator records the true lever arm and
      // stamps every sensor on the IMU's clock, so the truth is zero.
      c.segment(o, layout.Size(name)).setZero();
    } else {
      throw std::invalid_argument("the simulator draws no " + name);
    }
  }
  return c;
}

}  // namespace seanav::sim
