#include "seanav/solvers/options.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace seanav {
namespace {

std::string Bound(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return OptionNumberText(x);
}

std::string RangeText(double lo, double hi, bool lo_open, bool hi_open) {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "";
  if (has_lo && !has_hi) return (lo_open ? "> " : ">= ") + Bound(lo);
  if (!has_lo && has_hi) return (hi_open ? "< " : "<= ") + Bound(hi);
  return std::string(lo_open ? "(" : "[") + Bound(lo) + ", " + Bound(hi) + (hi_open ? ")" : "]");
}

[[noreturn]] void Expected(const std::string& name, const std::string& what,
                           const std::string& got) {
  throw std::invalid_argument("option '" + name + "': expected " + what + ", got '" + got + "'");
}

}  // namespace

std::string OptionNumberText(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

void OptionTable::Bool(const std::string& name, bool* field, const std::string& help) {
  Custom(
      {name, "bool", "", "", help, ""},
      [name, field](const std::string& v) {
        if (v == "true" || v == "1") {
          *field = true;
        } else if (v == "false" || v == "0") {
          *field = false;
        } else {
          Expected(name, "true or false", v);
        }
      },
      [field] { return std::string(*field ? "true" : "false"); });
}

void OptionTable::Number(const std::string& name, double* field, const std::string& unit,
                         const std::string& help, double lo, double hi, bool lo_open,
                         bool hi_open) {
  const std::string range = RangeText(lo, hi, lo_open, hi_open);
  Custom(
      {name, "number", unit, range, help, ""},
      [=](const std::string& v) {
        const char* b = v.c_str();
        char* end = nullptr;
        const double x = std::strtod(b, &end);
        if (v.empty() || end != b + v.size() || !std::isfinite(x))
          Expected(name, "a finite number" + (unit.empty() ? "" : " (" + unit + ")"), v);
        const bool below = lo_open ? !(x > lo) : !(x >= lo);
        const bool above = hi_open ? !(x < hi) : !(x <= hi);
        if (below || above) Expected(name, "a number in " + range, v);
        *field = x;
      },
      [field] { return OptionNumberText(*field); });
}

void OptionTable::Integer(const std::string& name, int* field, const std::string& help, int lo,
                          int hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  Custom(
      {name, "integer", "", range, help, ""},
      [=](const std::string& v) {
        const bool digits =
            !v.empty() && v.size() <= 9 &&
            v.find_first_not_of("0123456789", v[0] == '-' ? 1 : 0) == std::string::npos && v != "-";
        if (!digits) Expected(name, "an integer", v);
        const int x = std::stoi(v);
        if (x < lo || x > hi) Expected(name, "an integer in " + range, v);
        *field = x;
      },
      [field] { return std::to_string(*field); });
}

void OptionTable::Choice(const std::string& name, int* field,
                         const std::vector<std::string>& choices, const std::string& help) {
  std::string type;
  for (const std::string& c : choices) type += (type.empty() ? "" : "|") + c;
  Custom(
      {name, type, "", "", help, ""},
      [=](const std::string& v) {
        for (std::size_t i = 0; i < choices.size(); ++i)
          if (choices[i] == v) {
            *field = static_cast<int>(i);
            return;
          }
        Expected(name, "one of " + type, v);
      },
      [=] {
        return *field >= 0 && *field < static_cast<int>(choices.size())
                   ? choices[static_cast<std::size_t>(*field)]
                   : std::string("?");
      });
}

void OptionTable::Custom(OptionInfo info, std::function<void(const std::string&)> parse,
                         std::function<std::string()> print) {
  if (Find(info.name)) throw std::logic_error("option '" + info.name + "' bound twice");
  entries_.push_back({std::move(info), std::move(parse), std::move(print)});
}

const OptionTable::Entry* OptionTable::Find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.info.name == name) return &e;
  return nullptr;
}

bool OptionTable::Has(const std::string& name) const { return Find(name) != nullptr; }

void OptionTable::Set(const std::string& name, const std::string& value) {
  const Entry* e = Find(name);
  if (!e) {
    std::string known;
    for (const Entry& x : entries_) known += (known.empty() ? "" : ", ") + x.info.name;
    throw std::invalid_argument("unknown option '" + name + "' (options: " +
                                (known.empty() ? std::string("none") : known) + ")");
  }
  e->parse(value);
}

void OptionTable::Set(const OptionValues& values) {
  for (const auto& kv : values) Set(kv.first, kv.second);
}

std::vector<OptionInfo> OptionTable::List() const {
  std::vector<OptionInfo> out;
  for (const Entry& e : entries_) {
    OptionInfo i = e.info;
    i.value = e.print();
    out.push_back(i);
  }
  return out;
}

OptionValues OptionTable::Values() const {
  OptionValues out;
  for (const Entry& e : entries_) out.emplace_back(e.info.name, e.print());
  return out;
}

std::pair<std::string, std::string> ParseOptionAssignment(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set '" + text + "': expected key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void BindUnmodelledTimes(double* correlation_time, double* bias_instability_time, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Number("unmodelled_correlation_time", correlation_time, "s",
            "scale, misalignment and g-sensitivity errors as white noise of their variance times "
            "this",
            0.0, inf, true);
  t->Number("bias_instability_time", bias_instability_time, "s",
            "bias instability B as a bias random walk of density B^2 / this", 0.0, inf, true);
}

void BindImuGap(ImuGapOptions* gap, OptionTable* t) {
  const double inf = std::numeric_limits<double>::infinity();
  t->Number("imu_gap_factor", &gap->factor, "",
            "an IMU row longer than this x the data set's interval is a gap", 1.0, inf, true);
  t->Number("imu_gap_rate_sigma", &gap->rate_sigma, "rad/s",
            "the rate an IMU gap's held row misses (1-sigma per axis)", 0.0, inf);
  t->Number("imu_gap_force_sigma", &gap->specific_force_sigma, "m/s^2",
            "the specific force an IMU gap's held row misses (1-sigma per axis)", 0.0, inf);
}

}  // namespace seanav
