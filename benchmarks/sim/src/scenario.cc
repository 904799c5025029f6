#include "seanav/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "seanav/internal/yaml_reader.h"

namespace seanav::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = earth::kDegToRad;

using Reader = internal::YamlReader<ScenarioError>;

}  // namespace

std::string Scenario::Validate() const {
  if (name.empty()) return "name is empty";
  if (const std::string e = earth.Validate(); !e.empty()) return e;
  if (!(imu_rate_hz > 0.0) || !std::isfinite(imu_rate_hz)) return "imu rate must be > 0 Hz";
  // The IMU interval must be a whole number of ns so every row time is exact.
  const double dt_ns = 1e9 / imu_rate_hz;
  if (std::abs(dt_ns - std::round(dt_ns)) > 1e-6)
    return "imu rate must give a whole number of ns per row";
  if (const std::string e = gnss.Validate(); !e.empty()) return e;
  if (const std::string e = gnss_errors.Validate(); !e.empty()) return e;
  for (const ImuFaultSpec& f : imu_faults)
    if (const std::string e = f.Validate(); !e.empty()) return e;
  if (!(initial_speed >= 0.0)) return "initial speed must be >= 0";
  if (segments.empty()) return "no segments";
  for (const SimulatedSeries& m : measurements) {
    if (!(m.rate_hz > 0.0) || !std::isfinite(m.rate_hz))
      return "measurements " + m.kind + ": rate must be > 0 Hz";
    if (!(m.time_offset >= 0.0) || !(m.time_offset < 1.0 / m.rate_hz))
      return "measurements " + m.kind + ": time offset must be in [0, 1/rate)";
    if (!(m.latency >= 0.0) || m.latency > 10.0)
      return "measurements " + m.kind + ": latency must be in [0, 10] s";
    for (double x : m.sigma)
      if (!(x > 0.0) || !std::isfinite(x)) return "measurements " + m.kind + ": sigmas must be > 0";
  }
  for (int i = 0; i < 3; ++i)
    if (!(initial_sigma.pos(i) >= 0.0) || !(initial_sigma.vel(i) >= 0.0) ||
        !(initial_sigma.att(i) >= 0.0))
      return "initial sigmas must be >= 0";
  return {};
}

Scenario LoadScenario(const std::string& path) {
  Reader r(path);
  if (!fs::exists(path)) r.Fail("no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    r.Fail(std::string("cannot read: ") + e.what());
  }
  if (!root.IsMap()) r.Fail("expected a YAML mapping at the top level");
  r.Keys(root, "scenario",
         {"name", "seed_name", "description", "excites", "earth", "origin", "start_time_s",
          "initial", "imu", "gnss", "initial_sigma", "segments", "sea_state", "imu_offset_m",
          "measurements", "imu_faults"});
  Scenario s;
  s.source = path;
  s.name = r.String(root, "name", "scenario", true);
  s.seed_name = r.String(root, "seed_name", "scenario", false);
  s.description = r.String(root, "description", "scenario", false);
  s.excites = r.String(root, "excites", "scenario", false);
  const std::string earth = r.String(root, "earth", "scenario", true);
  if (earth == "flat") {
    s.earth.flat_earth = true;
  } else if (earth == "wgs84") {
    s.earth.flat_earth = false;
  } else {
    r.Fail(root["earth"], "earth: expected 'flat' or 'wgs84', got '" + earth + "'");
  }
  const YAML::Node origin = root["origin"];
  if (!origin) r.Fail(root, "missing 'origin'");
  r.Keys(origin, "origin", {"lat_deg", "lon_deg", "h_m", "gravity_m_s2"});
  s.earth.origin.lat = r.Number(origin, "lat_deg", "origin") * kDeg;
  s.earth.origin.lon = r.Number(origin, "lon_deg", "origin") * kDeg;
  s.earth.origin.h = r.Number(origin, "h_m", "origin", 0.0);
  if (origin["gravity_m_s2"]) {
    if (!s.earth.flat_earth)
      r.Fail(origin["gravity_m_s2"], "origin.gravity_m_s2: only for earth: flat");
    s.earth.flat_gravity = r.Number(origin, "gravity_m_s2", "origin");
  }
  if (std::abs(s.earth.origin.lat) > 89.0 * kDeg)
    r.Fail(origin,
           "origin.lat_deg: expected a latitude within +-89 deg (the n-frame is singular at the "
           "poles)");
  s.start_time = r.Number(root, "start_time_s", "scenario", 0.0);

  if (const YAML::Node ini = root["initial"]) {
    r.Keys(ini, "initial", {"speed_m_s", "heading_deg"});
    s.initial_speed = r.Number(ini, "speed_m_s", "initial", 0.0);
    s.initial_heading = r.Number(ini, "heading_deg", "initial", 0.0) * kDeg;
    if (s.initial_speed < 0.0) r.Fail(ini["speed_m_s"], "initial.speed_m_s: expected >= 0");
  }
  if (const YAML::Node imu = root["imu"]) {
    r.Keys(imu, "imu", {"rate_hz", "realistic_off"});
    s.imu_rate_hz = r.Number(imu, "rate_hz", "imu", 100.0);
    if (const YAML::Node off = imu["realistic_off"]) {
      if (!off.IsSequence()) r.Fail(off, "imu.realistic_off: expected a list of term names");
      for (std::size_t i = 0; i < off.size(); ++i) {
        const std::string name = off[i].as<std::string>();
        RealisticImuParams probe;
        try {
          SwitchOffRealisticTerm(name, &probe);
        } catch (const std::invalid_argument& e) {
          r.Fail(off[i], std::string("imu.realistic_off: ") + e.what());
        }
        s.realistic_off.push_back(name);
      }
    }
  }
  if (const YAML::Node g = root["gnss"]) {
    r.Keys(g, "gnss",
           {"rate_hz", "time_offset_s", "lever_arm_m", "sigma_pos_m", "velocity", "sigma_vel_m_s",
            "errors"});
    if (const YAML::Node e = g["errors"]) {
      r.Keys(
          e, "gnss.errors",
          {"gm_sigma_pos_m", "gm_tau_pos_s", "gm_sigma_vel_m_s", "gm_tau_vel_s",
           "outlier_probability", "outlier_size_m", "outlier_range_m", "latency_s", "outages_s"});
      GnssErrorParams& x = s.gnss_errors;
      x.gm_sigma_pos = r.Vec3(e, "gm_sigma_pos_m", "gnss.errors", x.gm_sigma_pos);
      x.gm_tau_pos = r.Number(e, "gm_tau_pos_s", "gnss.errors", x.gm_tau_pos);
      x.gm_sigma_vel = r.Vec3(e, "gm_sigma_vel_m_s", "gnss.errors", x.gm_sigma_vel);
      x.gm_tau_vel = r.Number(e, "gm_tau_vel_s", "gnss.errors", x.gm_tau_vel);
      x.outlier_probability = r.Number(e, "outlier_probability", "gnss.errors", 0.0);
      x.outlier_size = r.Number(e, "outlier_size_m", "gnss.errors", 0.0);
      if (const YAML::Node o = e["outlier_range_m"]) {
        if (!o.IsSequence() || o.size() != 2)
          r.Fail(o, "gnss.errors.outlier_range_m: expected [min, max] (m)");
        x.outlier_range_min = r.ToNumber(o[0], "gnss.errors.outlier_range_m");
        x.outlier_range_max = r.ToNumber(o[1], "gnss.errors.outlier_range_m");
        if (!(x.outlier_range_min >= 0.0) || !(x.outlier_range_max > x.outlier_range_min))
          r.Fail(o, "gnss.errors.outlier_range_m: expected 0 <= min < max (m)");
        if (e["outlier_size_m"])
          r.Fail(o,
                 "gnss.errors.outlier_range_m: give outlier_size_m (Gaussian per axis) or "
                 "outlier_range_m (uniform length), not both");
      }
      x.latency = r.Number(e, "latency_s", "gnss.errors", 0.0);
      if (const YAML::Node o = e["outages_s"]) {
        if (!o.IsSequence())
          r.Fail(o, "gnss.errors.outages_s: expected a list of [start, end] pairs (s)");
        for (std::size_t i = 0; i < o.size(); ++i) {
          if (!o[i].IsSequence() || o[i].size() != 2)
            r.Fail(o[i], "gnss.errors.outages_s: expected [start, end] (s from the start)");
          const double a = r.ToNumber(o[i][0], "gnss.errors.outages_s"),
                       b = r.ToNumber(o[i][1], "gnss.errors.outages_s");
          if (!(b > a)) r.Fail(o[i], "gnss.errors.outages_s: an outage needs start < end");
          x.outages.emplace_back(a, b);
        }
      }
    }
    s.gnss.rate_hz = r.Number(g, "rate_hz", "gnss", s.gnss.rate_hz);
    s.gnss.time_offset = r.Number(g, "time_offset_s", "gnss", 0.0);
    s.gnss.lever_arm_b = r.Vec3(g, "lever_arm_m", "gnss", s.gnss.lever_arm_b);
    s.gnss.sigma_pos = r.Vec3(g, "sigma_pos_m", "gnss", s.gnss.sigma_pos);
    s.gnss.velocity = r.Bool(g, "velocity", "gnss", true);
    s.gnss.sigma_vel = r.Vec3(g, "sigma_vel_m_s", "gnss", s.gnss.sigma_vel);
  }
  if (const YAML::Node is = root["initial_sigma"]) {
    r.Keys(is, "initial_sigma", {"pos_m", "vel_m_s", "att_deg"});
    s.initial_sigma.pos = r.Vec3(is, "pos_m", "initial_sigma", s.initial_sigma.pos);
    s.initial_sigma.vel = r.Vec3(is, "vel_m_s", "initial_sigma", s.initial_sigma.vel);
    s.initial_sigma.att = r.Vec3(is, "att_deg", "initial_sigma", s.initial_sigma.att / kDeg) * kDeg;
  }

  if (const YAML::Node w = root["sea_state"]) {
    r.Keys(w, "sea_state",
           {"number", "hs_m", "tp_s", "spectrum", "gamma", "direction_deg", "components", "seed",
            "roll_period_s", "roll_damping", "vessel_length_m", "vessel_beam_m"});
    s.has_waves = true;
    // A whole number in [0, max], checked before its cast (a double out of an integer's range
    // is undefined behaviour to cast).
    auto whole = [&](const std::string& key, double def, double max) {
      const double x = r.Number(w, key, "sea_state", def);
      if (x != std::floor(x) || x < 0.0 || x > max)
        r.Fail(w[key], "sea_state." + key + ": expected a whole number in [0, " +
                           std::to_string(static_cast<long long>(max)) + "]");
      return x;
    };
    if (w["number"]) {
      const double n = whole("number", 0.0, 1e6);
      try {
        s.sea = SeaStatePreset(static_cast<int>(n));
      } catch (const std::invalid_argument& e) {
        r.Fail(w["number"], std::string("sea_state.number: ") + e.what());
      }
    }
    s.sea.significant_height = r.Number(w, "hs_m", "sea_state", s.sea.significant_height);
    s.sea.peak_period = r.Number(w, "tp_s", "sea_state", s.sea.peak_period);
    const std::string spec = r.String(w, "spectrum", "sea_state", false);
    if (spec == "jonswap") {
      s.sea.spectrum = SeaState::Spectrum::kJonswap;
    } else if (spec == "pm" || spec.empty()) {
      if (!spec.empty()) s.sea.spectrum = SeaState::Spectrum::kPiersonMoskowitz;
    } else {
      r.Fail(w["spectrum"], "sea_state.spectrum: expected pm or jonswap, got '" + spec + "'");
    }
    s.sea.gamma = r.Number(w, "gamma", "sea_state", s.sea.gamma);
    s.sea.direction = r.Number(w, "direction_deg", "sea_state", s.sea.direction / kDeg) * kDeg;
    s.sea.num_components = static_cast<int>(whole("components", s.sea.num_components, 1e6));
    s.wave_seed = static_cast<std::uint64_t>(whole("seed", 0.0, 9007199254740992.0));  // 2^53
    s.sea.vessel.roll_period = r.Number(w, "roll_period_s", "sea_state", s.sea.vessel.roll_period);
    s.sea.vessel.roll_damping = r.Number(w, "roll_damping", "sea_state", s.sea.vessel.roll_damping);
    s.sea.vessel.length = r.Number(w, "vessel_length_m", "sea_state", s.sea.vessel.length);
    s.sea.vessel.beam = r.Number(w, "vessel_beam_m", "sea_state", s.sea.vessel.beam);
    if (const std::string e = s.sea.Validate(); !e.empty()) r.Fail(w, "sea_state: " + e);
  }
  s.imu_offset_b = r.Vec3(root, "imu_offset_m", "scenario", s.imu_offset_b);

  if (const YAML::Node fs_node = root["imu_faults"]) {
    if (!fs_node.IsSequence()) r.Fail(fs_node, "imu_faults: expected a list of faults");
    for (std::size_t i = 0; i < fs_node.size(); ++i) {
      const YAML::Node n = fs_node[i];
      const std::string where = "imu_faults[" + std::to_string(i + 1) + "]";
      r.Keys(n, where, {"type", "axis", "start_s", "duration_s", "range"});
      ImuFaultSpec f;
      try {
        f.type = ParseImuFaultType(r.String(n, "type", where, true));
        if (n["axis"]) f.axis = ParseImuAxis(r.String(n, "axis", where, true));
      } catch (const std::invalid_argument& e) {
        r.Fail(n, where + ": " + e.what());
      }
      f.start = r.Number(n, "start_s", where);
      f.duration = r.Number(n, "duration_s", where);
      f.range = r.Number(n, "range", where, 0.0);
      if (const std::string e = f.Validate(); !e.empty()) r.Fail(n, where + ": " + e);
      s.imu_faults.push_back(f);
    }
  }
  if (const YAML::Node ms = root["measurements"]) {
    if (!ms.IsSequence()) r.Fail(ms, "measurements: expected a list of sensors");
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const YAML::Node n = ms[i];
      const std::string where = "measurements[" + std::to_string(i + 1) + "]";
      r.Keys(n, where, {"kind", "rate_hz", "time_offset_s", "sigma", "latency_s", "params"});
      SimulatedSeries m;
      m.kind = r.String(n, "kind", where, true);
      const MeasurementKindInfo* info = FindMeasurementKind(m.kind);
      if (!info) {
        std::string known;
        for (const MeasurementKindInfo* k : MeasurementKinds())
          known += (known.empty() ? "" : ", ") + k->kind;
        r.Fail(n["kind"], where + ".kind: unknown measurement kind '" + m.kind +
                              "' (registered: " + known + ")");
      }
      m.rate_hz = r.Number(n, "rate_hz", where, 1.0);
      m.time_offset = r.Number(n, "time_offset_s", where, 0.0);
      m.latency = r.Number(n, "latency_s", where, 0.0);
      const YAML::Node sg = n["sigma"];
      if (!sg || !sg.IsSequence() || static_cast<int>(sg.size()) != info->dim)
        r.Fail(
            sg ? sg : n, where + ".sigma: expected a list of " + std::to_string(info->dim) +
                             " sigmas (one per component: " +
                             [&] {
                               std::string c;
                               for (const std::string& k : info->components)
                                 c += (c.empty() ? "" : ", ") + k;
                               return c;
                             }() +
                             ")");
      for (std::size_t j = 0; j < sg.size(); ++j)
        m.sigma.push_back(r.ToNumber(sg[j], where + ".sigma"));
      if (const YAML::Node p = n["params"]) m.params = r.NamedNumbers(p, where + ".params");
      try {
        (void)info->make(m.params);
      } catch (const std::invalid_argument& e) {
        r.Fail(n, where + ".params: " + e.what());
      }
      s.measurements.push_back(m);
    }
  }

  const YAML::Node segs = root["segments"];
  if (!segs) r.Fail(root, "missing 'segments'");
  if (!segs.IsSequence() || segs.size() == 0) r.Fail(segs, "segments: expected a non-empty list");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const YAML::Node n = segs[i];
    const std::string where = "segments[" + std::to_string(i + 1) + "]";
    if (!n.IsMap()) r.Fail(n, where + ": expected a mapping with a 'type'");
    Segment g;
    g.source_line = n.Mark().line + 1;
    const std::string type = r.String(n, "type", where, true);
    if (type == "speed") {
      r.Keys(n, where, {"type", "to_m_s", "duration_s"});
      g.type = Segment::Type::kSpeed;
      g.target_speed = r.Number(n, "to_m_s", where);
      g.duration = r.Number(n, "duration_s", where);
    } else if (type == "cruise") {
      r.Keys(n, where, {"type", "duration_s"});
      g.type = Segment::Type::kCruise;
      g.duration = r.Number(n, "duration_s", where);
    } else if (type == "turn") {
      r.Keys(n, where, {"type", "angle_deg", "rate_deg_s", "radius_m", "ramp_s"});
      g.type = Segment::Type::kTurn;
      g.turn_angle = r.Number(n, "angle_deg", where) * kDeg;
      if (n["rate_deg_s"]) g.turn_rate = r.Number(n, "rate_deg_s", where) * kDeg;
      if (n["radius_m"]) g.turn_radius = r.Number(n, "radius_m", where);
      if (n["rate_deg_s"] && n["radius_m"])
        r.Fail(n, where + ": give rate_deg_s or radius_m, not both");
      if (!n["rate_deg_s"] && !n["radius_m"])
        r.Fail(n, where + ": a turn needs rate_deg_s or radius_m");
      if ((n["rate_deg_s"] && g.turn_rate <= 0.0) || (n["radius_m"] && g.turn_radius <= 0.0))
        r.Fail(n, where +
                      ": rate_deg_s / radius_m must be > 0 (the sign of angle_deg gives the side)");
      g.ramp = r.Number(n, "ramp_s", where, g.ramp);
    } else {
      r.Fail(n, where + ": unknown type '" + type + "' (expected speed, cruise or turn)");
    }
    s.segments.push_back(g);
  }
  if (const std::string e = s.Validate(); !e.empty()) r.Fail(e);
  try {
    (void)s.MakeVoyage();
  } catch (const std::invalid_argument& e) {
    r.Fail(e.what());
  }
  return s;
}

std::string FindScenario(const std::string& name_or_path, const std::vector<std::string>& dirs) {
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  std::string looked = name_or_path;
  for (const auto& d : dirs) {
    const fs::path p = fs::path(d) / (name_or_path + ".yaml");
    if (fs::exists(p)) return p.string();
    looked += ", " + p.string();
  }
  throw ScenarioError("scenario '" + name_or_path + "' not found (looked for: " + looked + ")");
}

}  // namespace seanav::sim
