// Strict CSV reading and exact number formatting for seanav's files (docs/dataset_format.md).
//
// The reader accepts exactly one header line (compared with the expected column names) and rows
// of exactly that many fields; anything else is a DataError "file:line:column: what was
// expected, what was found". Nothing is skipped silently: no comment lines, no blank lines
// except a final newline.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "seanav/core/atomic_file.h"
#include "seanav/core/time.h"

namespace seanav {

/// An error in an input file; what() names the file, line and column where known.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvReader {
 public:
  /// Opens `path` and checks its header against `columns`. Throws DataError.
  CsvReader(std::string path, std::vector<std::string> columns);

  /// Reads the next row; false at the end of the file. Throws DataError for a wrong field count.
  bool Next();
  /// Field `col` (0-based) of the current row as a finite number. Throws DataError.
  double Number(int col) const;
  /// Field `col` as time in seconds with at most 9 decimals, converted exactly to ns.
  TimeNs Time(int col) const;
  int line() const { return line_; }  ///< 1-based line number of the current row
  const std::string& path() const { return path_; }
  /// Throws a DataError at the current line and column `col` (0-based; -1 for the whole line).
  [[noreturn]] void Fail(int col, const std::string& what) const;

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ifstream in_;
  std::string buf_;
  std::vector<std::string_view> fields_;
  int line_ = 0;
  bool seen_blank_ = false;
};

/// Shortest decimal text that reads back to exactly the same double (std::to_chars).
std::string FormatDouble(double x);
/// t in seconds with exactly 9 decimals: exact for any ns time.
std::string FormatTime(TimeNs t);
/// Parses "[-]S[.F]" (F at most 9 digits) exactly into ns; false if malformed.
bool ParseTime(std::string_view s, TimeNs* t);

/// Writes a CSV file with a header; throws DataError if it cannot be written. The file appears
/// whole at Close() (or when the writer goes out of scope normally), never partial: it is
/// written under a temporary name and renamed (core/atomic_file.h).
class CsvWriter {
 public:
  CsvWriter(std::string path, const std::vector<std::string>& columns);
  CsvWriter& Time(TimeNs t);
  CsvWriter& Number(double x);
  void EndRow();
  void Close();  ///< flushes, checks and renames into place; throws DataError on failure

 private:
  std::string path_;
  AtomicFile file_;
  std::string row_;
  bool first_ = true;
};

}  // namespace seanav
