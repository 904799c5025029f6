// Internal (not installed; core and sim build with it): strict reading of seanav's YAML files
// (scenarios, dataset.yaml and its records), and the exact number formatting they are written
// with. Every error names the file and, where yaml-cpp
// knows it, the line, and says what was expected. Error is the exception type thrown
// (ScenarioError, DataError).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "seanav/core/csv.h"  // FormatDouble

namespace seanav::internal {

template <typename Error>
class YamlReader {
 public:
  /// line_offset: added to yaml-cpp's line numbers, for text that starts at that line of `file`
  /// (a section kept apart, as dataset.yaml's records).
  explicit YamlReader(std::string file, int line_offset = 0)
      : file_(std::move(file)), line_offset_(line_offset) {}

  [[noreturn]] void Fail(const YAML::Node& n, const std::string& msg) const {
    std::ostringstream o;
    o << file_;
    if (n.IsDefined() && n.Mark().line >= 0) o << ':' << n.Mark().line + 1 + line_offset_;
    o << ": " << msg;
    throw Error(o.str());
  }
  [[noreturn]] void Fail(const std::string& msg) const { throw Error(file_ + ": " + msg); }

  /// Rejects keys not in `allowed`.
  void Keys(const YAML::Node& map, const std::string& where,
            const std::set<std::string>& allowed) const {
    if (!map.IsMap()) Fail(map, where + ": expected a mapping");
    for (const auto& kv : map) {
      const std::string k = KeyName(kv.first, where);
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first, where + ": unknown key '" + k + "' (expected one of: " + list + ")");
      }
    }
  }
  /// The value at `key`; an error if it is missing.
  YAML::Node Get(const YAML::Node& map, const std::string& key, const std::string& where) const {
    if (!map.IsMap()) Fail(map, where + ": expected a mapping");
    const YAML::Node n = map[key];
    if (!n) Fail(map, where + ": missing '" + key + "'");
    return n;
  }
  double ToNumber(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) Fail(n, what + ": expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, what + ": expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) Fail(n, what + ": expected a finite number");
    return v;
  }
  double Number(const YAML::Node& map, const std::string& key, const std::string& where) const {
    return ToNumber(Get(map, key, where), where + "." + key);
  }
  double Number(const YAML::Node& map, const std::string& key, const std::string& where,
                double def) const {
    const YAML::Node n = Optional(map, key, where);
    return n ? ToNumber(n, where + "." + key) : def;
  }
  Eigen::Vector3d Vec3(const YAML::Node& map, const std::string& key,
                       const std::string& where) const {
    return ToVec3(Get(map, key, where), where + "." + key);
  }
  Eigen::Vector3d Vec3(const YAML::Node& map, const std::string& key, const std::string& where,
                       const Eigen::Vector3d& def) const {
    const YAML::Node n = Optional(map, key, where);
    return n ? ToVec3(n, where + "." + key) : def;
  }
  /// A scalar as text; "" if absent and not required.
  std::string String(const YAML::Node& map, const std::string& key, const std::string& where,
                     bool required = true) const {
    const YAML::Node n = Optional(map, key, where);
    if (!n) {
      if (required) Fail(map, where + ": missing '" + key + "'");
      return {};
    }
    if (!n.IsScalar()) Fail(n, where + "." + key + ": expected a string");
    return n.Scalar();
  }
  bool Bool(const YAML::Node& map, const std::string& key, const std::string& where,
            bool def) const {
    const YAML::Node n = Optional(map, key, where);
    if (!n) return def;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, where + "." + key + ": expected true or false");
    }
  }
  /// A mapping of named numbers or lists of numbers (a measurement kind's parameters), e.g.
  /// {offset_m: [0, 0, 1.2], scale: 1}.
  std::map<std::string, std::vector<double>> NamedNumbers(const YAML::Node& map,
                                                          const std::string& what) const {
    if (!map.IsMap()) Fail(map, what + ": expected a mapping of named numbers");
    std::map<std::string, std::vector<double>> out;
    for (const auto& kv : map) {
      const std::string key = KeyName(kv.first, what);
      std::vector<double> v;
      if (kv.second.IsSequence()) {
        for (std::size_t j = 0; j < kv.second.size(); ++j)
          v.push_back(ToNumber(kv.second[j], what + "." + key));
      } else {
        v.push_back(ToNumber(kv.second, what + "." + key));
      }
      out[key] = v;
    }
    return out;
  }
  const std::string& file() const { return file_; }

 private:
  /// The value at `key` of a mapping, undefined if absent; an error if `map` is no mapping
  /// (yaml-cpp would throw its own exception for a scalar).
  YAML::Node Optional(const YAML::Node& map, const std::string& key,
                      const std::string& where) const {
    if (!map.IsMap()) Fail(map, where + ": expected a mapping");
    return map[key];
  }
  /// A mapping's key as text; an error for a key that is a list or a mapping.
  std::string KeyName(const YAML::Node& key, const std::string& where) const {
    if (!key.IsScalar()) Fail(key, where + ": expected a key name, got a list or a mapping");
    return key.Scalar();
  }
  Eigen::Vector3d ToVec3(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 3) Fail(n, what + ": expected a list of 3 numbers");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) v(static_cast<int>(i)) = ToNumber(n[i], what);
    return v;
  }

  std::string file_;
  int line_offset_ = 0;
};

/// Writing: a number as its shortest exact text (a YAML round trip is exact), and flow lists.
inline YAML::Node YamlNumber(double x) { return YAML::Node(FormatDouble(x)); }
inline YAML::Node YamlList(const double* x, int n) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i) node.push_back(FormatDouble(x[i]));
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}
inline YAML::Node YamlVec3(const Eigen::Vector3d& v) { return YamlList(v.data(), 3); }
/// A 3x3 matrix as 9 numbers, row-major.
inline YAML::Node YamlMatrix3(const Eigen::Matrix3d& m) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = m;
  return YamlList(r.data(), 9);
}

}  // namespace seanav::internal
