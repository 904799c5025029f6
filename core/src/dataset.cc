#include "seanav/core/dataset.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "seanav/core/atomic_file.h"
#include "seanav/internal/imu_params_yaml.h"
#include "seanav/internal/yaml_reader.h"

namespace seanav {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = earth::kDegToRad;

using internal::ImuUnmodelledNode;
using internal::ReadImuNoise;
using internal::ReadImuUnmodelled;
using internal::WithImuNoiseKeys;
using internal::WriteImuNoise;
using internal::YamlNumber;
using internal::YamlVec3;
using YamlIn = internal::YamlReader<DataError>;

// The CSV of each series, in order: its own `file` where given, else "<kind>.csv", or
// "<kind>_2.csv", "<kind>_3.csv", ... when an earlier series (or one that names its file) has
// that name already, so that two series of one kind never write one file. Throws DataError
// when two series name the same file, or one names a file the data set's own tables use.
std::vector<std::string> SeriesFiles(const std::vector<MeasurementSeries>& series,
                                     const std::string& dir) {
  std::set<std::string> used = {"imu.csv", "gnss.csv", "truth.csv"};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string& f = series[k].file;
    if (f.empty()) continue;
    if (!used.insert(f).second)
      throw DataError(dir + ": measurement series " + std::to_string(k + 1) + " (" +
                      series[k].kind + ") names the file '" + f +
                      "', which another series or the data set's own tables already use");
  }
  std::vector<std::string> files;
  for (const MeasurementSeries& ms : series) {
    if (!ms.file.empty()) {
      files.push_back(ms.file);
      continue;
    }
    std::string name = ms.kind + ".csv";
    for (int n = 2; used.count(name); ++n) name = ms.kind + "_" + std::to_string(n) + ".csv";
    used.insert(name);
    files.push_back(name);
  }
  return files;
}

std::string KnownKinds() {
  std::string list;
  for (const MeasurementKindInfo* k : MeasurementKinds())
    list += (list.empty() ? "" : ", ") + k->kind;
  return list;
}

const DatasetRecord* FindRecord(const DatasetInfo& i, const std::string& path) {
  const DatasetRecord* found = nullptr;
  for (const DatasetRecord& r : i.records) {
    bool known = false;
    for (const std::string& p : DatasetRecordPaths()) known = known || p == r.path;
    if (!known) throw DataError("data set record at '" + r.path + "': not a record place");
    if (r.path == path) {
      if (found) throw DataError("data set record '" + path + "' given twice");
      found = &r;
    }
  }
  return found;
}

YAML::Node RecordNode(const DatasetRecord& r, const DatasetInfo& i) {
  try {
    const YAML::Node n = YAML::Load(r.yaml);
    if (!n.IsMap()) throw DataError("data set record '" + r.path + "': expected a mapping");
    return n;
  } catch (const YAML::Exception& e) {
    throw DataError((i.source.empty() ? std::string("data set") : i.source) + ": record '" +
                    r.path + "': not valid YAML: " + e.what());
  }
}

DatasetRecord MakeRecord(const std::string& path, const YAML::Node& n, const YamlIn& in) {
  if (!n.IsMap()) in.Fail(n, path + ": expected a mapping");
  YAML::Emitter em;
  em << n;
  return DatasetRecord{path, em.c_str(), n.Mark().line + 1};
}

void CheckTime(const CsvReader& r, TimeNs t, TimeNs* prev, bool* have_prev) {
  if (*have_prev && t <= *prev)
    r.Fail(0, "time " + FormatTime(t) + " s does not increase (previous row: " + FormatTime(*prev) +
                  " s)");
  *prev = t;
  *have_prev = true;
}

earth::Geodetic ReadGeodetic(const CsvReader& r, int col) {
  earth::Geodetic g;
  g.lat = r.Number(col) * kDeg;
  g.lon = r.Number(col + 1) * kDeg;
  g.h = r.Number(col + 2);
  if (std::abs(g.lat) > M_PI / 2) r.Fail(col, "latitude outside [-90, 90] deg");
  return g;
}

Eigen::Vector3d Read3(const CsvReader& r, int col) {
  return {r.Number(col), r.Number(col + 1), r.Number(col + 2)};
}

void CheckSigmas(const CsvReader& r, int col) {
  for (int i = 0; i < 3; ++i)
    if (!(r.Number(col + i) > 0.0)) r.Fail(col + i, "a sigma must be > 0");
}

}  // namespace

const std::vector<std::string>& ImuColumns() {
  static const std::vector<std::string> c = {"t_s",          "gyro_x_rad_s", "gyro_y_rad_s",
                                             "gyro_z_rad_s", "accel_x_m_s2", "accel_y_m_s2",
                                             "accel_z_m_s2"};
  return c;
}

std::vector<std::string> GnssColumns(bool with_velocity, bool correlations, bool quality) {
  std::vector<std::string> c = {"t_s",       "lat_deg",   "lon_deg",  "h_m",
                                "sigma_n_m", "sigma_e_m", "sigma_d_m"};
  if (correlations)
    for (const char* x : {"corr_ne", "corr_ed", "corr_dn"}) c.push_back(x);
  if (with_velocity) {
    for (const char* x :
         {"vn_m_s", "ve_m_s", "vd_m_s", "sigma_vn_m_s", "sigma_ve_m_s", "sigma_vd_m_s"})
      c.push_back(x);
    if (correlations)
      for (const char* x : {"corr_vne", "corr_ved", "corr_vdn"}) c.push_back(x);
  }
  if (quality) c.push_back("quality");
  return c;
}

namespace {

// sigma (N, E, D) and correlations (NE, ED, DN) as a covariance.
Eigen::Matrix3d Covariance(const Eigen::Vector3d& sigma, const Eigen::Vector3d& corr) {
  Eigen::Matrix3d R = sigma.cwiseAbs2().asDiagonal();
  R(0, 1) = R(1, 0) = corr(0) * sigma(0) * sigma(1);
  R(1, 2) = R(2, 1) = corr(1) * sigma(1) * sigma(2);
  R(2, 0) = R(0, 2) = corr(2) * sigma(2) * sigma(0);
  return R;
}

// Reads three correlations at col and checks them (each in (-1, 1), the covariance positive
// definite with those sigmas).
Eigen::Vector3d ReadCorrelations(const CsvReader& r, int col, const Eigen::Vector3d& sigma) {
  const Eigen::Vector3d c = Read3(r, col);
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(c(k)) < 1.0)) r.Fail(col + k, "a correlation must be in (-1, 1)");
  if (Eigen::LLT<Eigen::Matrix3d>(Covariance(sigma, c)).info() != Eigen::Success)
    r.Fail(col, "the sigmas and correlations do not make a positive definite covariance");
  return c;
}

}  // namespace

Eigen::Matrix3d GnssFix::PositionCovariance() const { return Covariance(sigma_pos, corr_pos); }
Eigen::Matrix3d GnssFix::VelocityCovariance() const { return Covariance(sigma_vel, corr_vel); }

const std::vector<std::string>& TruthColumns() {
  static const std::vector<std::string> c = {
      "t_s",       "lat_deg",    "lon_deg",     "h_m",         "vn_m_s",
      "ve_m_s",    "vd_m_s",     "qw",          "qx",          "qy",
      "qz",        "bg_x_rad_s", "bg_y_rad_s",  "bg_z_rad_s",  "ba_x_m_s2",
      "ba_y_m_s2", "ba_z_m_s2",  "ant_lat_deg", "ant_lon_deg", "ant_h_m"};
  return c;
}

std::vector<std::string> SeriesColumns(const MeasurementKindInfo& kind) {
  std::vector<std::string> c = {"t_s"};
  for (const std::string& k : kind.components) c.push_back(k);
  for (const std::string& k : kind.components) c.push_back("sigma_" + k);
  for (std::size_t a = 0; a < kind.components.size(); ++a)
    for (std::size_t b = a + 1; b < kind.components.size(); ++b)
      c.push_back("corr_" + kind.components[a] + "_" + kind.components[b]);
  return c;
}

const std::vector<std::string>& DatasetRecordPaths() {
  static const std::vector<std::string> p = {"imu_realistic", "gnss.errors", "import"};
  return p;
}

std::string PlatformName(Platform p) {
  switch (p) {
    case Platform::kVessel:
      return "vessel";
    case Platform::kLand:
      return "land";
    case Platform::kUnknown:
      break;
  }
  return "unknown";
}

std::optional<Platform> PlatformFromName(const std::string& name) {
  if (name == "vessel") return Platform::kVessel;
  if (name == "land") return Platform::kLand;
  if (name == "unknown") return Platform::kUnknown;
  return std::nullopt;
}

std::string GnssSetup::Validate() const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "gnss rate must be > 0 Hz";
  if (!(time_offset >= 0.0) || !(time_offset < 1.0 / rate_hz))
    return "gnss time offset must be in [0, 1/rate)";
  if (!lever_arm_b.allFinite()) return "gnss lever arm must be finite";
  if (!(latency >= 0.0) || latency > 1.0) return "gnss latency must be in [0, 1] s";
  if (velocity_latency && (!(*velocity_latency >= 0.0) || *velocity_latency > 1.0))
    return "gnss velocity latency must be in [0, 1] s";
  for (int i = 0; i < 3; ++i)
    if (!(correlated_sigma_pos(i) >= 0.0) || !(correlated_sigma_vel(i) >= 0.0) ||
        !std::isfinite(correlated_sigma_pos(i)) || !std::isfinite(correlated_sigma_vel(i)))
      return "gnss correlated sigmas must be finite and >= 0";
  if (!(correlated_tau_pos >= 0.0) || !(correlated_tau_vel >= 0.0) ||
      !std::isfinite(correlated_tau_pos) || !std::isfinite(correlated_tau_vel))
    return "gnss correlation times must be finite and >= 0";
  if ((!correlated_sigma_pos.isZero() && !(correlated_tau_pos > 0.0)) ||
      (!correlated_sigma_vel.isZero() && !(correlated_tau_vel > 0.0)))
    return "gnss correlated errors need a correlation time > 0";
  for (int i = 0; i < 3; ++i) {
    if (!(sigma_pos(i) > 0.0) || !std::isfinite(sigma_pos(i)))
      return "gnss position sigmas must be finite and > 0";
    if (velocity && (!(sigma_vel(i) > 0.0) || !std::isfinite(sigma_vel(i))))
      return "gnss velocity sigmas must be finite and > 0";
  }
  return {};
}

NavState Dataset::InitialNavState() const {
  const EarthModel earth(info.earth);
  NavState s;
  s.t = info.initial.t;
  s.pos_llh_or_ned = earth.FromGeodetic(info.initial.pos);
  s.v_n = info.initial.v_n;
  s.q_nb = info.initial.q_nb;
  return s;
}

void InitialFromDataset(const Dataset& d, const EarthModelOptions& processing_earth,
                        NominalState* x, ErrorCovariance* P0) {
  const EarthModel earth(processing_earth);
  const InitialEstimate& e = d.info.initial;
  x->nav.t = e.t;
  x->nav.pos_llh_or_ned = earth.FromGeodetic(e.pos);
  x->nav.v_n = e.v_n;
  x->nav.q_nb = e.q_nb;
  x->b_g = e.b_g;
  x->b_a = e.b_a;
  P0->setZero();
  P0->block<3, 3>(kPos, kPos).diagonal() = e.sigma.pos.cwiseAbs2();
  P0->block<3, 3>(kVel, kVel).diagonal() = e.sigma.vel.cwiseAbs2();
  P0->block<3, 3>(kAtt, kAtt).diagonal() = e.sigma.att.cwiseAbs2();
  P0->block<3, 3>(kBg, kBg).diagonal() = e.sigma_b_g.cwiseAbs2();
  P0->block<3, 3>(kBa, kBa).diagonal() = e.sigma_b_a.cwiseAbs2();
}

void WriteDataset(const Dataset& d, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir + ": cannot create the directory: " + ec.message());
  // Before anything is written: a clash of series file names throws here.
  const std::vector<std::string> series_files = SeriesFiles(d.series, dir);
  const DatasetInfo& i = d.info;
  YAML::Node y;
  y["format"] = "seanav-dataset 1";
  y["name"] = i.name;
  y["scenario"] = i.scenario;
  y["description"] = i.description;
  y["model"] = i.model;
  y["imu_grade"] = i.imu_grade;
  if (i.platform != Platform::kUnknown) y["platform"] = PlatformName(i.platform);
  y["seed"] = std::to_string(i.seed);
  y["earth"] = i.earth.flat_earth ? "flat" : "wgs84";
  y["origin"]["lat_deg"] = YamlNumber(i.earth.origin.lat / kDeg);
  y["origin"]["lon_deg"] = YamlNumber(i.earth.origin.lon / kDeg);
  y["origin"]["h_m"] = YamlNumber(i.earth.origin.h);
  if (i.earth.flat_earth)
    y["origin"]["gravity_m_s2"] =
        YamlNumber(EarthModel(i.earth).Gravity(Eigen::Vector3d::Zero())(2));
  YAML::Node imu;
  imu["file"] = "imu.csv";
  imu["rows"] = d.imu.size();
  imu["rate_hz"] = YamlNumber(i.imu_rate_hz);
  WriteImuNoise(i.imu_noise, imu);
  if (!i.imu_unmodelled.IsZero()) imu["unmodelled"] = ImuUnmodelledNode(i.imu_unmodelled);
  y["imu"] = imu;
  YAML::Node g;
  g["file"] = "gnss.csv";
  g["rows"] = d.gnss.size();
  g["rate_hz"] = YamlNumber(i.gnss.rate_hz);
  g["time_offset_s"] = YamlNumber(i.gnss.time_offset);
  g["lever_arm_m"] = YamlVec3(i.gnss.lever_arm_b);
  g["velocity"] = i.gnss.velocity;
  g["sigma_pos_m"] = YamlVec3(i.gnss.sigma_pos);
  if (i.gnss.velocity) g["sigma_vel_m_s"] = YamlVec3(i.gnss.sigma_vel);
  if (i.gnss.latency != 0.0) g["latency_s"] = YamlNumber(i.gnss.latency);
  if (i.gnss.velocity_latency && *i.gnss.velocity_latency != i.gnss.latency)
    g["velocity_latency_s"] = YamlNumber(*i.gnss.velocity_latency);
  if (i.gnss.correlations) g["correlations"] = true;
  if (i.gnss.quality) g["quality"] = true;
  if (!i.gnss.correlated_sigma_pos.isZero() || !i.gnss.correlated_sigma_vel.isZero()) {
    YAML::Node c;
    c["sigma_pos_m"] = YamlVec3(i.gnss.correlated_sigma_pos);
    c["tau_pos_s"] = YamlNumber(i.gnss.correlated_tau_pos);
    c["sigma_vel_m_s"] = YamlVec3(i.gnss.correlated_sigma_vel);
    c["tau_vel_s"] = YamlNumber(i.gnss.correlated_tau_vel);
    g["correlated"] = c;
  }
  if (const DatasetRecord* r = FindRecord(i, "gnss.errors")) g["errors"] = RecordNode(*r, i);
  y["gnss"] = g;
  if (const DatasetRecord* r = FindRecord(i, "imu_realistic"))
    y["imu_realistic"] = RecordNode(*r, i);
  if (const DatasetRecord* r = FindRecord(i, "import")) y["import"] = RecordNode(*r, i);
  if (!d.truth.empty()) {
    y["truth"]["file"] = "truth.csv";
    y["truth"]["rows"] = d.truth.size();
    y["truth"]["rate_hz"] = YamlNumber(i.truth_rate_hz);
  }
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    const MeasurementSeries& ms = d.series[k];
    YAML::Node n;
    n["kind"] = ms.kind;
    n["file"] = series_files[k];
    n["rows"] = ms.rows.size();
    if (ms.latency != 0.0) n["latency_s"] = YamlNumber(ms.latency);
    if (!ms.params.empty()) {
      YAML::Node p;
      for (const auto& kv : ms.params)
        p[kv.first] = internal::YamlList(kv.second.data(), static_cast<int>(kv.second.size()));
      n["params"] = p;
    }
    y["measurements"].push_back(n);
  }
  YAML::Node ini;
  const InitialEstimate& e = i.initial;
  ini["t_s"] = FormatTime(e.t);
  ini["lat_deg"] = YamlNumber(e.pos.lat / kDeg);
  ini["lon_deg"] = YamlNumber(e.pos.lon / kDeg);
  ini["h_m"] = YamlNumber(e.pos.h);
  ini["v_n_m_s"] = YamlVec3(e.v_n);
  YAML::Node q(YAML::NodeType::Sequence);
  for (double c : {e.q_nb.w(), e.q_nb.x(), e.q_nb.y(), e.q_nb.z()}) q.push_back(FormatDouble(c));
  q.SetStyle(YAML::EmitterStyle::Flow);
  ini["q_nb_wxyz"] = q;
  ini["gyro_bias_rad_s"] = YamlVec3(e.b_g);
  ini["accel_bias_m_s2"] = YamlVec3(e.b_a);
  ini["sigma_pos_m"] = YamlVec3(e.sigma.pos);
  ini["sigma_vel_m_s"] = YamlVec3(e.sigma.vel);
  ini["sigma_att_deg"] = YamlVec3(e.sigma.att / kDeg);
  ini["sigma_gyro_bias_rad_s"] = YamlVec3(e.sigma_b_g);
  ini["sigma_accel_bias_m_s2"] = YamlVec3(e.sigma_b_a);
  y["initial"] = ini;

  YAML::Emitter em;
  em << YAML::Comment(
      "seanav data set; format: docs/dataset_format.md. Units in the key names; "
      "frames: docs/conventions.md.");
  em << y;
  const std::string yaml_path = (fs::path(dir) / "dataset.yaml").string();
  WriteFileAtomically(yaml_path, std::string(em.c_str()) + "\n");

  {
    CsvWriter w((fs::path(dir) / "imu.csv").string(), ImuColumns());
    for (const ImuSample& s : d.imu) {
      w.Time(s.t);
      for (int k = 0; k < 3; ++k) w.Number(s.w_b(k));
      for (int k = 0; k < 3; ++k) w.Number(s.f_b(k));
      w.EndRow();
    }
    w.Close();
  }
  {
    const bool corr = i.gnss.correlations;
    CsvWriter w((fs::path(dir) / "gnss.csv").string(),
                GnssColumns(i.gnss.velocity, corr, i.gnss.quality));
    for (const GnssFix& f : d.gnss) {
      if (!corr && (!f.corr_pos.isZero() || !f.corr_vel.isZero()))
        throw DataError(dir + ": the GNSS fix at t = " + FormatTime(f.t) +
                        " s has correlations, but gnss.correlations is false (they would be lost)");
      w.Time(f.t).Number(f.pos.lat / kDeg).Number(f.pos.lon / kDeg).Number(f.pos.h);
      for (int k = 0; k < 3; ++k) w.Number(f.sigma_pos(k));
      if (corr)
        for (int k = 0; k < 3; ++k) w.Number(f.corr_pos(k));
      if (i.gnss.velocity) {
        for (int k = 0; k < 3; ++k) w.Number(f.v_n(k));
        for (int k = 0; k < 3; ++k) w.Number(f.sigma_vel(k));
        if (corr)
          for (int k = 0; k < 3; ++k) w.Number(f.corr_vel(k));
      }
      if (i.gnss.quality) w.Number(f.quality);
      w.EndRow();
    }
    w.Close();
  }
  const fs::path truth_path = fs::path(dir) / "truth.csv";
  if (!d.truth.empty()) {
    CsvWriter w(truth_path.string(), TruthColumns());
    for (const TruthRecord& r : d.truth) {
      w.Time(r.t).Number(r.pos.lat / kDeg).Number(r.pos.lon / kDeg).Number(r.pos.h);
      for (int k = 0; k < 3; ++k) w.Number(r.v_n(k));
      w.Number(r.q_nb.w()).Number(r.q_nb.x()).Number(r.q_nb.y()).Number(r.q_nb.z());
      for (int k = 0; k < 3; ++k) w.Number(r.b_g(k));
      for (int k = 0; k < 3; ++k) w.Number(r.b_a(k));
      w.Number(r.antenna.lat / kDeg).Number(r.antenna.lon / kDeg).Number(r.antenna.h);
      w.EndRow();
    }
    w.Close();
  } else {
    fs::remove(truth_path, ec);  // a stale truth from an earlier run must not be read as this one's
  }
  for (std::size_t si = 0; si < d.series.size(); ++si) {
    const MeasurementSeries& ms = d.series[si];
    const MeasurementKindInfo* info = FindMeasurementKind(ms.kind);
    if (!info) throw DataError(dir + ": measurement kind '" + ms.kind + "' is not registered");
    const int n = info->dim;
    CsvWriter w((fs::path(dir) / series_files[si]).string(), SeriesColumns(*info));
    for (const Measurement& m : ms.rows) {
      if (m.z.size() != n || m.R.rows() != n || m.R.cols() != n)
        throw DataError(dir + ": a " + ms.kind + " row at t = " + FormatTime(m.t) +
                        " s does not have the kind's " + std::to_string(n) + " components");
      w.Time(m.t);
      for (int k = 0; k < n; ++k) w.Number(m.z(k));
      for (int k = 0; k < n; ++k) w.Number(std::sqrt(m.R(k, k)));
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) w.Number(m.R(a, b) / std::sqrt(m.R(a, a) * m.R(b, b)));
      w.EndRow();
    }
    w.Close();
  }
}

Dataset ReadDataset(const std::string& dir) {
  if (!fs::is_directory(dir))
    throw DataError(dir + ": not a directory (expected a data set folder)");
  const std::string yaml_path = (fs::path(dir) / "dataset.yaml").string();
  if (!fs::exists(yaml_path)) throw DataError(yaml_path + ": missing (every data set has one)");
  YamlIn in(yaml_path);
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const YAML::ParserException& e) {
    throw DataError(yaml_path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
  if (!y.IsMap()) throw DataError(yaml_path + ": expected a mapping");
  in.Keys(y, "dataset",
          {"format", "name", "scenario", "description", "model", "imu_grade", "platform", "seed",
           "earth", "origin", "imu", "gnss", "initial", "truth", "measurements", "imu_realistic",
           "import"});
  if (in.String(y, "format", "dataset") != "seanav-dataset 1")
    in.Fail(y["format"], "format: expected 'seanav-dataset 1'");
  Dataset d;
  DatasetInfo& i = d.info;
  i.name = in.String(y, "name", "dataset");
  i.scenario = y["scenario"] ? y["scenario"].Scalar() : "";
  i.description = y["description"] ? y["description"].Scalar() : "";
  i.model = in.String(y, "model", "dataset");
  i.imu_grade = in.String(y, "imu_grade", "dataset");
  if (y["platform"]) {
    const std::optional<Platform> p = PlatformFromName(in.String(y, "platform", "dataset"));
    if (!p) in.Fail(y["platform"], "platform: expected vessel, land or unknown");
    i.platform = *p;
  }
  try {
    i.seed = std::stoull(in.String(y, "seed", "dataset"));
  } catch (const std::exception&) {
    in.Fail(y["seed"], "seed: expected a non-negative integer");
  }
  const std::string earth = in.String(y, "earth", "dataset");
  if (earth != "flat" && earth != "wgs84") in.Fail(y["earth"], "earth: expected flat or wgs84");
  i.earth.flat_earth = earth == "flat";
  const YAML::Node o = in.Get(y, "origin", "dataset");
  in.Keys(o, "origin", {"lat_deg", "lon_deg", "h_m", "gravity_m_s2"});
  i.earth.origin.lat = in.Number(o, "lat_deg", "origin") * kDeg;
  i.earth.origin.lon = in.Number(o, "lon_deg", "origin") * kDeg;
  i.earth.origin.h = in.Number(o, "h_m", "origin");
  if (i.earth.flat_earth) i.earth.flat_gravity = in.Number(o, "gravity_m_s2", "origin");
  if (const std::string e = i.earth.Validate(); !e.empty()) in.Fail(o, e);

  const YAML::Node imu = in.Get(y, "imu", "dataset");
  in.Keys(imu, "imu", WithImuNoiseKeys({"file", "rows", "rate_hz", "unmodelled"}));
  i.imu_rate_hz = in.Number(imu, "rate_hz", "imu");
  i.imu_noise = ReadImuNoise(in, imu, "imu");
  if (const std::string e = i.imu_noise.Validate(); !e.empty()) in.Fail(imu, "imu: " + e);
  if (const YAML::Node u = imu["unmodelled"]) {
    const std::string w = "imu.unmodelled";
    i.imu_unmodelled = ReadImuUnmodelled(in, u, w);
    if (const std::string e = i.imu_unmodelled.Validate(); !e.empty()) in.Fail(u, w + ": " + e);
  }
  if (!(i.imu_rate_hz > 0.0)) in.Fail(imu, "imu.rate_hz: expected > 0");
  const YAML::Node g = in.Get(y, "gnss", "dataset");
  in.Keys(g, "gnss",
          {"file", "rows", "rate_hz", "time_offset_s", "lever_arm_m", "velocity", "sigma_pos_m",
           "sigma_vel_m_s", "latency_s", "velocity_latency_s", "correlations", "quality",
           "correlated", "errors"});
  i.gnss.rate_hz = in.Number(g, "rate_hz", "gnss");
  i.gnss.time_offset = in.Number(g, "time_offset_s", "gnss", 0.0);
  i.gnss.lever_arm_b = in.Vec3(g, "lever_arm_m", "gnss");
  try {
    i.gnss.velocity = in.Get(g, "velocity", "gnss").as<bool>();
  } catch (const YAML::Exception&) {
    in.Fail(g["velocity"], "gnss.velocity: expected true or false");
  }
  i.gnss.sigma_pos = in.Vec3(g, "sigma_pos_m", "gnss");
  // The nominal velocity sigma means something only with velocity fixes.
  i.gnss.sigma_vel = i.gnss.velocity || g["sigma_vel_m_s"] ? in.Vec3(g, "sigma_vel_m_s", "gnss")
                                                           : Eigen::Vector3d::Zero();
  i.gnss.latency = in.Number(g, "latency_s", "gnss", 0.0);
  i.gnss.correlations = in.Bool(g, "correlations", "gnss", false);
  i.gnss.quality = in.Bool(g, "quality", "gnss", false);
  if (const YAML::Node c = g["correlated"]) {
    const std::string w = "gnss.correlated";
    in.Keys(c, w, {"sigma_pos_m", "tau_pos_s", "sigma_vel_m_s", "tau_vel_s"});
    i.gnss.correlated_sigma_pos = in.Vec3(c, "sigma_pos_m", w, Eigen::Vector3d::Zero());
    i.gnss.correlated_tau_pos = in.Number(c, "tau_pos_s", w, 0.0);
    i.gnss.correlated_sigma_vel = in.Vec3(c, "sigma_vel_m_s", w, Eigen::Vector3d::Zero());
    i.gnss.correlated_tau_vel = in.Number(c, "tau_vel_s", w, 0.0);
    if (const std::string e = i.gnss.Validate(); !e.empty()) in.Fail(c, w + ": " + e);
  }
  if (!(i.gnss.latency >= 0.0) || i.gnss.latency > 1.0)
    in.Fail(g["latency_s"], "gnss.latency_s: expected a latency in [0, 1] s");
  if (g["velocity_latency_s"]) {
    i.gnss.velocity_latency = in.Number(g, "velocity_latency_s", "gnss");
    if (!(*i.gnss.velocity_latency >= 0.0) || *i.gnss.velocity_latency > 1.0)
      in.Fail(g["velocity_latency_s"], "gnss.velocity_latency_s: expected a latency in [0, 1] s");
  }

  i.source = yaml_path;
  // The simulator's records: kept as they are (sim/provenance.h reads them).
  if (const YAML::Node e = g["errors"]) i.records.push_back(MakeRecord("gnss.errors", e, in));
  if (const YAML::Node re = y["imu_realistic"])
    i.records.push_back(MakeRecord("imu_realistic", re, in));
  if (const YAML::Node im = y["import"]) i.records.push_back(MakeRecord("import", im, in));

  const YAML::Node ini = in.Get(y, "initial", "dataset");
  in.Keys(ini, "initial",
          {"t_s", "lat_deg", "lon_deg", "h_m", "v_n_m_s", "q_nb_wxyz", "gyro_bias_rad_s",
           "accel_bias_m_s2", "sigma_pos_m", "sigma_vel_m_s", "sigma_att_deg",
           "sigma_gyro_bias_rad_s", "sigma_accel_bias_m_s2"});
  InitialEstimate& e = i.initial;
  if (!ParseTime(in.String(ini, "t_s", "initial"), &e.t))
    in.Fail(ini["t_s"], "initial.t_s: expected seconds with at most 9 decimals");
  e.pos.lat = in.Number(ini, "lat_deg", "initial") * kDeg;
  e.pos.lon = in.Number(ini, "lon_deg", "initial") * kDeg;
  e.pos.h = in.Number(ini, "h_m", "initial");
  e.v_n = in.Vec3(ini, "v_n_m_s", "initial");
  const YAML::Node q = in.Get(ini, "q_nb_wxyz", "initial");
  if (!q.IsSequence() || q.size() != 4)
    in.Fail(q, "initial.q_nb_wxyz: expected 4 numbers qw, qx, qy, qz");
  const std::string qw = "initial.q_nb_wxyz";
  e.q_nb = Eigen::Quaterniond(in.ToNumber(q[0], qw), in.ToNumber(q[1], qw), in.ToNumber(q[2], qw),
                              in.ToNumber(q[3], qw));
  if (std::abs(e.q_nb.norm() - 1.0) > 1e-6) in.Fail(q, "initial.q_nb_wxyz: not a unit quaternion");
  e.q_nb.normalize();
  e.b_g = in.Vec3(ini, "gyro_bias_rad_s", "initial");
  e.b_a = in.Vec3(ini, "accel_bias_m_s2", "initial");
  e.sigma.pos = in.Vec3(ini, "sigma_pos_m", "initial");
  e.sigma.vel = in.Vec3(ini, "sigma_vel_m_s", "initial");
  e.sigma.att = in.Vec3(ini, "sigma_att_deg", "initial") * kDeg;
  e.sigma_b_g = in.Vec3(ini, "sigma_gyro_bias_rad_s", "initial");
  e.sigma_b_a = in.Vec3(ini, "sigma_accel_bias_m_s2", "initial");

  auto rows = [&](const YAML::Node& sec, const std::string& where) -> std::size_t {
    const YAML::Node n = in.Get(sec, "rows", where);
    try {
      return n.as<std::size_t>();
    } catch (const YAML::Exception&) {
      in.Fail(n, where + ".rows: expected a count");
    }
  };
  auto check_count = [&](const CsvReader& r, std::size_t got, std::size_t want) {
    if (got != want)
      throw DataError(r.path() + ": " + std::to_string(got) + " data rows, but dataset.yaml says " +
                      std::to_string(want) + " (truncated or edited file?)");
  };

  {
    CsvReader r((fs::path(dir) / in.String(imu, "file", "imu")).string(), ImuColumns());
    TimeNs prev = e.t;
    bool have = true;  // IMU rows start after the initial time
    while (r.Next()) {
      ImuSample s;
      s.t = r.Time(0);
      if (s.t <= prev && d.imu.empty())
        r.Fail(0, "the first IMU row must end after the initial time " + FormatTime(e.t) + " s");
      CheckTime(r, s.t, &prev, &have);
      s.w_b = Read3(r, 1);
      s.f_b = Read3(r, 4);
      d.imu.push_back(s);
    }
    check_count(r, d.imu.size(), rows(imu, "imu"));
  }
  {
    CsvReader r((fs::path(dir) / in.String(g, "file", "gnss")).string(),
                GnssColumns(i.gnss.velocity, i.gnss.correlations, i.gnss.quality));
    TimeNs prev = 0;
    bool have = false;
    const int c = i.gnss.correlations ? 3 : 0;  // the correlation columns after each sigma triple
    while (r.Next()) {
      GnssFix f;
      f.t = r.Time(0);
      CheckTime(r, f.t, &prev, &have);
      f.pos = ReadGeodetic(r, 1);
      CheckSigmas(r, 4);
      f.sigma_pos = Read3(r, 4);
      if (c) f.corr_pos = ReadCorrelations(r, 7, f.sigma_pos);
      if (i.gnss.velocity) {
        f.has_velocity = true;
        f.v_n = Read3(r, 7 + c);
        CheckSigmas(r, 10 + c);
        f.sigma_vel = Read3(r, 10 + c);
        if (c) f.corr_vel = ReadCorrelations(r, 13 + c, f.sigma_vel);
      }
      if (i.gnss.quality) {
        const int col = static_cast<int>(GnssColumns(i.gnss.velocity, i.gnss.correlations).size());
        const double flag = r.Number(col);
        if (flag != std::floor(flag) || flag < 0.0 || flag > 99.0)
          r.Fail(col, "quality: expected a whole flag in [0, 99] (RTKLIB's Q)");
        f.quality = static_cast<int>(flag);
      }
      d.gnss.push_back(f);
    }
    check_count(r, d.gnss.size(), rows(g, "gnss"));
  }
  if (const YAML::Node t = y["truth"]) {
    in.Keys(t, "truth", {"file", "rows", "rate_hz"});
    i.truth_rate_hz = in.Number(t, "rate_hz", "truth");
    CsvReader r((fs::path(dir) / in.String(t, "file", "truth")).string(), TruthColumns());
    TimeNs prev = 0;
    bool have = false;
    while (r.Next()) {
      TruthRecord x;
      x.t = r.Time(0);
      CheckTime(r, x.t, &prev, &have);
      x.pos = ReadGeodetic(r, 1);
      x.v_n = Read3(r, 4);
      x.q_nb = Eigen::Quaterniond(r.Number(7), r.Number(8), r.Number(9), r.Number(10));
      if (std::abs(x.q_nb.norm() - 1.0) > 1e-6)
        r.Fail(7, "qw, qx, qy, qz is not a unit quaternion");
      x.b_g = Read3(r, 11);
      x.b_a = Read3(r, 14);
      x.antenna = ReadGeodetic(r, 17);
      d.truth.push_back(x);
    }
    check_count(r, d.truth.size(), rows(t, "truth"));
  }
  if (const YAML::Node ms = y["measurements"]) {
    if (!ms.IsSequence()) in.Fail(ms, "measurements: expected a list of series");
    std::set<std::string> files_read = {"imu.csv", "gnss.csv", "truth.csv"};
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const YAML::Node n = ms[k];
      const std::string where = "measurements[" + std::to_string(k + 1) + "]";
      in.Keys(n, where, {"kind", "file", "rows", "latency_s", "params"});
      MeasurementSeries series;
      series.kind = in.String(n, "kind", where);
      const MeasurementKindInfo* info = FindMeasurementKind(series.kind);
      if (!info)
        in.Fail(n["kind"], where + ".kind: unknown measurement kind '" + series.kind +
                               "' (registered: " + KnownKinds() +
                               "); a program that reads it must register the kind first");
      if (series.kind == "gnss_position" || series.kind == "gnss_velocity")
        in.Fail(n["kind"], where + ".kind: GNSS fixes belong in gnss.csv, not in a series");
      series.file = in.String(n, "file", where);
      if (!files_read.insert(series.file).second)
        in.Fail(n["file"], where + ".file: '" + series.file +
                               "' is already read as another series or the data set's own table");
      series.latency = in.Number(n, "latency_s", where, 0.0);
      if (!(series.latency >= 0.0) || series.latency > 10.0)
        in.Fail(n["latency_s"], where + ".latency_s: expected a latency in [0, 10] s");
      if (const YAML::Node p = n["params"]) series.params = in.NamedNumbers(p, where + ".params");
      try {
        (void)info->make(series.params);  // the parameters must make a model
      } catch (const std::invalid_argument& err) {
        in.Fail(n["params"] ? n["params"] : n, where + ".params: " + err.what());
      }
      const int dim = info->dim;
      CsvReader r((fs::path(dir) / series.file).string(), SeriesColumns(*info));
      TimeNs prev = 0;
      bool have = false;
      while (r.Next()) {
        Measurement m;
        m.t = r.Time(0);
        CheckTime(r, m.t, &prev, &have);
        m.z.resize(dim);
        for (int c = 0; c < dim; ++c) m.z(c) = r.Number(1 + c);
        Eigen::VectorXd sigma(dim);
        for (int c = 0; c < dim; ++c) {
          sigma(c) = r.Number(1 + dim + c);
          if (!(sigma(c) > 0.0)) r.Fail(1 + dim + c, "a sigma must be > 0");
        }
        m.R = sigma.cwiseAbs2().asDiagonal();
        int col = 1 + 2 * dim;
        for (int a = 0; a < dim; ++a)
          for (int b = a + 1; b < dim; ++b, ++col) {
            const double rho = r.Number(col);
            if (!(std::abs(rho) < 1.0)) r.Fail(col, "a correlation must be in (-1, 1)");
            m.R(a, b) = m.R(b, a) = rho * sigma(a) * sigma(b);
          }
        if (dim > 2 && Eigen::LLT<Eigen::MatrixXd>(m.R).info() != Eigen::Success)
          r.Fail(-1, "the sigmas and correlations do not make a positive definite covariance");
        series.rows.push_back(std::move(m));
      }
      check_count(r, series.rows.size(), rows(n, where));
      d.series.push_back(std::move(series));
    }
  }
  return d;
}

}  // namespace seanav
