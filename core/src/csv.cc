#include "seanav/core/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace seanav {
namespace {

std::vector<std::string_view> Split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t c = s.find(',', start);
    if (c == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, c - start));
    start = c + 1;
  }
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

CsvReader::CsvReader(std::string path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  in_.open(path_);
  if (!in_) throw DataError(path_ + ": cannot open (missing file or no permission)");
  line_ = 1;
  if (!std::getline(in_, buf_))
    throw DataError(path_ + ":1: empty file, expected the header " + Join(columns_));
  if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
  const auto got = Split(buf_);
  for (std::size_t i = 0; i < std::max(got.size(), columns_.size()); ++i) {
    const std::string_view g = i < got.size() ? got[i] : std::string_view("(nothing)");
    const std::string_view e =
        i < columns_.size() ? std::string_view(columns_[i]) : std::string_view("(end of line)");
    if (g != e) {
      std::ostringstream o;
      o << path_ << ":1:" << i + 1 << ": header: expected '" << e << "', got '" << g
        << "' (the header must be exactly " << Join(columns_) << ")";
      throw DataError(o.str());
    }
  }
}

bool CsvReader::Next() {
  while (std::getline(in_, buf_)) {
    ++line_;
    if (!buf_.empty() && buf_.back() == '\r') buf_.pop_back();
    if (buf_.empty()) {
      seen_blank_ = true;
      continue;
    }
    if (seen_blank_)
      Fail(-1, "blank line inside the data (line " + std::to_string(line_ - 1) + ")");
    fields_ = Split(buf_);
    if (fields_.size() != columns_.size()) {
      std::ostringstream o;
      o << "expected " << columns_.size() << " fields (" << Join(columns_) << "), got "
        << fields_.size();
      Fail(-1, o.str());
    }
    return true;
  }
  if (in_.bad()) throw DataError(path_ + ": read error after line " + std::to_string(line_));
  return false;
}

void CsvReader::Fail(int col, const std::string& what) const {
  std::ostringstream o;
  o << path_ << ':' << line_;
  if (col >= 0) o << ':' << col + 1 << " (" << columns_[static_cast<std::size_t>(col)] << ")";
  o << ": " << what;
  throw DataError(o.str());
}

double CsvReader::Number(int col) const {
  const std::string_view f = fields_[static_cast<std::size_t>(col)];
  double v = 0.0;
  const char* end = f.data() + f.size();
  const auto r = std::from_chars(f.data(), end, v);
  if (f.empty() || r.ec != std::errc() || r.ptr != end)
    Fail(col, "expected a number, got '" + std::string(f) + "'");
  if (!std::isfinite(v)) Fail(col, "expected a finite number, got '" + std::string(f) + "'");
  return v;
}

TimeNs CsvReader::Time(int col) const {
  const std::string_view f = fields_[static_cast<std::size_t>(col)];
  TimeNs t;
  if (!ParseTime(f, &t))
    Fail(col, "expected a time in seconds with at most 9 decimals, got '" + std::string(f) + "'");
  return t;
}

bool ParseTime(std::string_view s, TimeNs* t) {
  bool neg = false;
  if (!s.empty() && s.front() == '-') {
    neg = true;
    s.remove_prefix(1);
  }
  const std::size_t dot = s.find('.');
  const std::string_view ip = s.substr(0, dot);
  const std::string_view fp =
      dot == std::string_view::npos ? std::string_view() : s.substr(dot + 1);
  if (ip.empty() || ip.size() > 10) return false;  // 10 digits: see the bound below
  if (dot != std::string_view::npos && (fp.empty() || fp.size() > 9)) return false;
  std::int64_t sec = 0, frac = 0;
  for (char c : ip) {
    if (c < '0' || c > '9') return false;
    sec = sec * 10 + (c - '0');
  }
  for (std::size_t i = 0; i < 9; ++i) {
    int d = 0;
    if (i < fp.size()) {
      if (fp[i] < '0' || fp[i] > '9') return false;
      d = fp[i] - '0';
    }
    frac = frac * 10 + d;
  }
  // int64 ns hold 9223372036.85 s (292 years): a larger time is malformed, not an overflow.
  if (sec > (std::numeric_limits<std::int64_t>::max() - 999'999'999) / kNsPerSecond) return false;
  const std::int64_t ns = sec * kNsPerSecond + frac;
  *t = neg ? -ns : ns;
  return true;
}

std::string FormatDouble(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

std::string FormatTime(TimeNs t) {
  const bool neg = t < 0;
  const std::uint64_t a =
      neg ? static_cast<std::uint64_t>(-(t + 1)) + 1 : static_cast<std::uint64_t>(t);
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", neg ? "-" : "",
                static_cast<unsigned long long>(a / 1000000000ULL),
                static_cast<unsigned long long>(a % 1000000000ULL));
  return buf;
}

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& columns)
    : path_(std::move(path)), file_(path_) {
  file_.stream() << Join(columns) << '\n';
}

CsvWriter& CsvWriter::Time(TimeNs t) {
  if (!first_) row_ += ',';
  row_ += FormatTime(t);
  first_ = false;
  return *this;
}

CsvWriter& CsvWriter::Number(double x) {
  if (!first_) row_ += ',';
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  row_.append(buf, r.ptr);
  first_ = false;
  return *this;
}

void CsvWriter::EndRow() {
  row_ += '\n';
  file_.stream() << row_;
  row_.clear();
  first_ = true;
}

void CsvWriter::Close() { file_.Commit(); }

}  // namespace seanav
