#include "seanav/logs/imu_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "seanav/core/csv.h"
#include "seanav/internal/yaml_reader.h"

namespace seanav::logs {

namespace {

using Reader = internal::YamlReader<DataError>;

constexpr double kPi = 3.14159265358979323846;

// What one unit of the file is in SI (rad/s, rad; m/s^2, m/s), by name.
bool GyroUnit(const std::string& u, bool increments, double* scale) {
  if (increments) {
    if (u == "rad")
      *scale = 1.0;
    else if (u == "deg")
      *scale = kPi / 180.0;
    else
      return false;
  } else {
    if (u == "rad/s")
      *scale = 1.0;
    else if (u == "deg/s")
      *scale = kPi / 180.0;
    else if (u == "deg/h")
      *scale = kPi / 180.0 / 3600.0;
    else
      return false;
  }
  return true;
}
bool AccelUnit(const std::string& u, bool increments, double g, double* scale) {
  if (increments) {
    if (u == "m/s")
      *scale = 1.0;
    else
      return false;
  } else {
    if (u == "m/s^2")
      *scale = 1.0;
    else if (u == "g")
      *scale = g;
    else if (u == "mg")
      *scale = g * 1e-3;
    else
      return false;
  }
  return true;
}

void Columns(const Reader& r, const YAML::Node& map, const std::string& where, int out[3]) {
  const YAML::Node n = r.Get(map, "columns", where);
  if (!n.IsSequence() || n.size() != 3)
    r.Fail(n, where + ".columns: expected 3 column numbers (x, y, z; -N negates column N)");
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = r.ToNumber(n[i], where + ".columns");
    if (v != std::floor(v) || v == 0.0 || std::abs(v) > 1000)
      r.Fail(n[i], where + ".columns: expected a 1-based column number, -N to negate it");
    out[i] = static_cast<int>(v);
  }
}

ImuCsvMapping::Policy ReadPolicy(const Reader& r, const YAML::Node& map, const std::string& key,
                                 ImuCsvMapping::Policy def) {
  const YAML::Node n = map[key];
  if (!n) return def;
  const std::string s = r.String(map, key, "mapping");
  if (s == "drop") return ImuCsvMapping::Policy::kDrop;
  if (s == "refuse") return ImuCsvMapping::Policy::kRefuse;
  r.Fail(n, "mapping." + key + ": expected drop or refuse, got '" + s + "'");
}

struct Field {
  const char* begin;
  const char* end;
  std::size_t column;  // 1-based character column
};

}  // namespace

std::string ImuCsvMapping::Validate() const {
  if (header_lines < 0) return "header_lines must be >= 0";
  if (fields < 0) return "fields must be >= 0";
  if (time_column < 1) return "time.column must be a 1-based column";
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) return "time scale must be > 0";
  int max_col = time_column;
  for (int i = 0; i < 3; ++i) {
    if (gyro_columns[i] == 0 || accel_columns[i] == 0) return "every axis needs a column";
    max_col = std::max({max_col, std::abs(gyro_columns[i]), std::abs(accel_columns[i])});
  }
  if (fields > 0 && max_col > fields)
    return "a column (" + std::to_string(max_col) + ") lies beyond the " + std::to_string(fields) +
           " fields of a row";
  if (!(gyro_scale > 0.0) || !(accel_scale > 0.0)) return "unit scales must be > 0";
  if (time_base == TimeBase::kGpsSecondsOfWeek && gps_week < -1) return "gps week must be >= 0";
  return {};
}

ImuCsvMapping ReadImuMapping(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw DataError(path + ": cannot open the IMU mapping file");
  } catch (const YAML::Exception& e) {
    throw DataError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  const Reader r(path);
  r.Keys(root, "mapping",
         {"delimiter", "header_lines", "fields", "time", "gyro", "accel", "increments",
          "repeated_rows", "incomplete_last_line", "standard_gravity_m_s2", "description"});
  ImuCsvMapping m;
  m.source = path;
  if (root["delimiter"]) {
    const std::string d = r.String(root, "delimiter", "mapping");
    if (d == "\\t" || d == "tab")
      m.delimiter = '\t';
    else if (d.size() == 1 && d != "\"" && d != "." && d != "-" && d != "+")
      m.delimiter = d[0];
    else
      r.Fail(root["delimiter"], "mapping.delimiter: expected one character (or tab)");
  }
  auto whole = [&](const YAML::Node& map, const std::string& key, const std::string& where,
                   double def) {
    const double v = r.Number(map, key, where, def);
    if (v != std::floor(v) || v < 0 || v > 1e6)
      r.Fail(map[key], where + "." + key + ": expected a whole number >= 0");
    return static_cast<int>(v);
  };
  m.header_lines = whole(root, "header_lines", "mapping", 0);
  m.fields = whole(root, "fields", "mapping", 0);
  m.increments = r.Bool(root, "increments", "mapping", false);
  const double g = r.Number(root, "standard_gravity_m_s2", "mapping", 9.80665);
  if (!(g > 9.7 && g < 9.9))
    r.Fail(root["standard_gravity_m_s2"], "mapping.standard_gravity_m_s2: expected about 9.81");

  const YAML::Node t = r.Get(root, "time", "mapping");
  r.Keys(t, "mapping.time", {"column", "unit", "base", "week"});
  m.time_column = whole(t, "column", "mapping.time", 0);
  m.time_unit = r.String(t, "unit", "mapping.time");
  if (m.time_unit == "s")
    m.time_scale = 1.0;
  else if (m.time_unit == "ms")
    m.time_scale = 1e-3;
  else if (m.time_unit == "us")
    m.time_scale = 1e-6;
  else if (m.time_unit == "ns")
    m.time_scale = 1e-9;
  else
    r.Fail(t["unit"], "mapping.time.unit: expected s, ms, us or ns, got '" + m.time_unit + "'");
  const std::string base = r.String(t, "base", "mapping.time", false);
  if (base.empty() || base == "tick")
    m.time_base = ImuCsvMapping::TimeBase::kTick;
  else if (base == "gpst_s")
    m.time_base = ImuCsvMapping::TimeBase::kGpstSeconds;
  else if (base == "gps_sow")
    m.time_base = ImuCsvMapping::TimeBase::kGpsSecondsOfWeek;
  else
    r.Fail(t["base"], "mapping.time.base: expected tick, gpst_s or gps_sow, got '" + base + "'");
  if (t["week"]) m.gps_week = whole(t, "week", "mapping.time", 0);

  const YAML::Node gy = r.Get(root, "gyro", "mapping");
  r.Keys(gy, "mapping.gyro", {"columns", "unit"});
  Columns(r, gy, "mapping.gyro", m.gyro_columns);
  m.gyro_unit = r.String(gy, "unit", "mapping.gyro");
  if (!GyroUnit(m.gyro_unit, m.increments, &m.gyro_scale))
    r.Fail(gy["unit"],
           "mapping.gyro.unit: expected " +
               std::string(m.increments ? "rad or deg (increments)" : "rad/s, deg/s or deg/h") +
               ", got '" + m.gyro_unit + "'");
  const YAML::Node ac = r.Get(root, "accel", "mapping");
  r.Keys(ac, "mapping.accel", {"columns", "unit"});
  Columns(r, ac, "mapping.accel", m.accel_columns);
  m.accel_unit = r.String(ac, "unit", "mapping.accel");
  if (!AccelUnit(m.accel_unit, m.increments, g, &m.accel_scale))
    r.Fail(ac["unit"], "mapping.accel.unit: expected " +
                           std::string(m.increments ? "m/s (increments)" : "m/s^2, g or mg") +
                           ", got '" + m.accel_unit + "'");
  m.repeated_rows = ReadPolicy(r, root, "repeated_rows", ImuCsvMapping::Policy::kDrop);
  m.incomplete_last_line =
      ReadPolicy(r, root, "incomplete_last_line", ImuCsvMapping::Policy::kDrop);
  const std::string err = m.Validate();
  if (!err.empty()) r.Fail(root, "mapping: " + err);
  return m;
}

ImuCsv ReadImuCsv(const std::string& path, const ImuCsvMapping& m) {
  const std::string err = m.Validate();
  if (!err.empty()) throw DataError(m.source + ": " + err);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open the IMU log");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  int max_col = m.time_column;
  for (int i = 0; i < 3; ++i)
    max_col = std::max({max_col, std::abs(m.gyro_columns[i]), std::abs(m.accel_columns[i])});

  ImuCsv out;
  ImuCsvReport& rep = out.report;
  std::vector<Field> fields;
  std::vector<std::string> prev_sensor, sensor;  // the sensor fields' text, for repeats
  std::size_t pos = 0, line = 0;
  bool have_prev = false;
  double prev_t = 0.0;
  bool first_increment = m.increments;
  auto fail = [&](std::size_t col, const std::string& msg) -> void {
    throw DataError(path + ":" + std::to_string(line) +
                    (col ? ":" + std::to_string(col) : std::string()) + ": " + msg);
  };
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    const bool last_without_newline = eol == std::string::npos;
    if (last_without_newline) eol = text.size();
    ++line;
    std::size_t end = eol;
    const bool crlf = end > pos && text[end - 1] == '\r';
    if (crlf) --end;
    const std::size_t end_byte = last_without_newline ? eol : eol + 1;
    const char* b = text.data() + pos;
    const char* e = text.data() + end;
    pos = eol + 1;
    if (static_cast<int>(line) <= m.header_lines) continue;
    ++rep.lines;
    // A final line with no newline that does not parse (fewer fields, a cut number) is an
    // incomplete last line: a log cut while it was being written.
    fields.clear();
    for (const char* p = b;;) {
      const char* q = p;
      while (q < e && *q != m.delimiter) ++q;
      const char* fb = p;
      const char* fe = q;
      while (fb < fe && (*fb == ' ' || *fb == '\t') && m.delimiter != '\t') ++fb;
      while (fe > fb && (fe[-1] == ' ' || fe[-1] == '\t') && m.delimiter != '\t') --fe;
      fields.push_back({fb, fe, static_cast<std::size_t>(fb - b) + 1});
      if (q >= e) break;
      p = q + 1;
    }
    auto number = [&](int col, const char* what, double* v) -> bool {
      const Field& f = fields[static_cast<std::size_t>(std::abs(col)) - 1];
      const std::string s(f.begin, f.end);
      char* stop = nullptr;
      errno = 0;
      *v = std::strtod(s.c_str(), &stop);
      if (s.empty() || *stop != '\0' || errno == ERANGE || !std::isfinite(*v)) {
        if (last_without_newline && m.incomplete_last_line == ImuCsvMapping::Policy::kDrop)
          return false;
        fail(f.column, std::string(what) + ": expected a finite number, got '" + s + "'");
      }
      if (col < 0) *v = -*v;
      return true;
    };
    const bool count_ok = m.fields > 0 ? static_cast<int>(fields.size()) == m.fields
                                       : static_cast<int>(fields.size()) >= max_col;
    if (!count_ok) {
      if (b == e && last_without_newline) break;  // nothing after the final newline
      if (last_without_newline && m.incomplete_last_line == ImuCsvMapping::Policy::kDrop) {
        rep.incomplete_line = line;
        break;
      }
      fail(0, "expected " +
                  (m.fields > 0 ? std::to_string(m.fields) + " fields"
                                : "at least " + std::to_string(max_col) + " fields") +
                  " separated by '" + std::string(1, m.delimiter) + "', found " +
                  std::to_string(fields.size()) +
                  (last_without_newline ? " (an incomplete last line: the mapping's "
                                          "incomplete_last_line is refuse)"
                                        : ""));
    }
    ImuCsvRow row;
    row.line = line;
    row.end_byte = end_byte;
    row.crlf = crlf;
    double t = 0.0;
    bool ok = number(m.time_column, "time", &t);
    Eigen::Vector3d w, f;
    for (int i = 0; ok && i < 3; ++i) ok = number(m.gyro_columns[i], "gyro", &w(i));
    for (int i = 0; ok && i < 3; ++i) ok = number(m.accel_columns[i], "accel", &f(i));
    if (!ok) {
      rep.incomplete_line = line;
      break;
    }
    row.time_s = t * m.time_scale;
    // A repeated row: every sensor field as the previous row's, whatever its stamp.
    sensor.clear();
    for (int i = 0; i < 3; ++i) {
      const Field& fg = fields[static_cast<std::size_t>(std::abs(m.gyro_columns[i])) - 1];
      const Field& fa = fields[static_cast<std::size_t>(std::abs(m.accel_columns[i])) - 1];
      sensor.emplace_back(fg.begin, fg.end);
      sensor.emplace_back(fa.begin, fa.end);
    }
    if (have_prev && sensor == prev_sensor) {
      if (m.repeated_rows == ImuCsvMapping::Policy::kRefuse)
        fail(0, "this row repeats the previous row's sensor values (line " +
                    std::to_string(line - 1) +
                    "); the mapping's repeated_rows is refuse (drop counts and drops them)");
      ++rep.repeated;
      if (rep.repeated_lines.size() < 10) rep.repeated_lines.push_back(line);
      continue;
    }
    if (have_prev && !(row.time_s > prev_t)) {
      std::ostringstream o;
      o.precision(15);
      o << "time " << t << " does not increase (the previous kept row's is "
        << prev_t / m.time_scale << ")";
      fail(fields[static_cast<std::size_t>(m.time_column) - 1].column, o.str());
    }
    if (m.increments) {
      if (first_increment) {
        // No interval before the first row: its increments cannot become rates.
        first_increment = false;
        rep.first_increment_dropped = 1;
        prev_sensor = sensor;
        have_prev = true;
        prev_t = row.time_s;
        continue;
      }
      const double dt = row.time_s - prev_t;
      w /= dt;
      f /= dt;
    }
    row.w_s = w * m.gyro_scale;
    row.f_s = f * m.accel_scale;
    prev_sensor = sensor;
    have_prev = true;
    prev_t = row.time_s;
    out.rows.push_back(row);
  }
  rep.rows = out.rows.size();
  if (out.rows.size() >= 2) {
    std::vector<double> steps;
    steps.reserve(out.rows.size() - 1);
    for (std::size_t i = 1; i < out.rows.size(); ++i) {
      const double s = out.rows[i].time_s - out.rows[i - 1].time_s;
      steps.push_back(s);
      ++rep.step_ms_counts[std::round(s * 1e4) / 10.0];
    }
    std::vector<double> sorted = steps;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    rep.median_step_s = sorted[sorted.size() / 2];
    rep.min_step_s = *std::min_element(steps.begin(), steps.end());
    rep.max_step_s = *std::max_element(steps.begin(), steps.end());
    for (std::size_t i = 0; i < steps.size(); ++i)
      if (steps[i] > 2.5 * rep.median_step_s)
        rep.gaps.emplace_back(out.rows[i + 1].time_s, steps[i]);
  }
  return out;
}

std::vector<std::string> ImuCsvReportLines(const ImuCsvReport& r) {
  std::vector<std::string> out;
  std::ostringstream o;
  o << "IMU rows: " << r.lines << " read, " << r.rows << " kept";
  out.push_back(o.str());
  o.str("");
  o << "  repeated rows (sensor values as the previous row's) dropped: " << r.repeated;
  if (!r.repeated_lines.empty()) {
    o << " (lines";
    for (std::size_t i = 0; i < r.repeated_lines.size(); ++i)
      o << (i ? ", " : " ") << r.repeated_lines[i];
    if (r.repeated > r.repeated_lines.size()) o << ", ...";
    o << ")";
  }
  out.push_back(o.str());
  if (r.incomplete_line)
    out.push_back("  incomplete last line dropped: line " + std::to_string(r.incomplete_line));
  if (r.first_increment_dropped)
    out.push_back("  first row dropped: increments without an interval before them");
  o.str("");
  o.precision(4);
  o << "  stamp steps: median " << r.median_step_s * 1e3 << " ms, min " << r.min_step_s * 1e3
    << " ms, max " << r.max_step_s * 1e3 << " ms; by step (ms):";
  std::size_t shown = 0;
  for (const auto& [ms, n] : r.step_ms_counts) {
    if (++shown > 12) {
      o << " ...";
      break;
    }
    o << " " << ms << ":" << n;
  }
  out.push_back(o.str());
  o.str("");
  o << "  gaps (steps > 2.5 median steps): " << r.gaps.size();
  for (std::size_t i = 0; i < r.gaps.size() && i < 5; ++i)
    o << (i ? ", " : " (") << r.gaps[i].second << " s before t=" << r.gaps[i].first << " s";
  if (!r.gaps.empty()) o << (r.gaps.size() > 5 ? ", ...)" : ")");
  out.push_back(o.str());
  return out;
}

}  // namespace seanav::logs
