// Whitespace-separated text lines for the readers of seanav::logs (private to this folder):
// fields with their 1-based column, and the numbers in them, with errors naming
// path:line:column and what was expected (DataError, core/csv.h).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "seanav/core/csv.h"

namespace seanav::logs::internal {

/// One whitespace-separated field with its 1-based column.
struct Field {
  std::string text;
  std::size_t column = 0;
};

/// The fields of a line, split at spaces, tabs and carriage returns (a CRLF file reads as LF).
inline std::vector<Field> Split(const std::string& line) {
  std::vector<Field> f;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    f.push_back({line.substr(start, i - start), start + 1});
  }
  return f;
}

/// Reads the fields of one line and refuses with path:line:column.
class LineReader {
 public:
  LineReader(const std::string& path, std::size_t line) : path_(path), line_(line) {}
  [[noreturn]] void Fail(const Field& f, const std::string& msg) const {
    throw DataError(path_ + ":" + std::to_string(line_) + ":" + std::to_string(f.column) + ": " +
                    msg);
  }
  [[noreturn]] void Fail(const std::string& msg) const {
    throw DataError(path_ + ":" + std::to_string(line_) + ": " + msg);
  }
  /// A finite number (NaN, infinities and out-of-range values are refused).
  double Number(const Field& f, const char* what) const {
    const char* s = f.text.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      Fail(f, std::string(what) + ": expected a number, got '" + f.text + "'");
    return v;
  }
  /// An integer, also written as a float with a zero fraction ("1.0000000").
  int Integer(const Field& f, const char* what) const {
    const double v = Number(f, what);
    if (v != std::floor(v) || std::abs(v) > 1e9)
      Fail(f, std::string(what) + ": expected a whole number, got '" + f.text + "'");
    return static_cast<int>(v);
  }

 private:
  const std::string& path_;
  std::size_t line_;
};

}  // namespace seanav::logs::internal
