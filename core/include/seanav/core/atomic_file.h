// Output files that appear whole or not at all: written under a temporary name beside their
// path and renamed onto it when complete (rename within one folder replaces the old file in
// one step on POSIX file systems). A failed or interrupted write leaves what was at the path
// as it was, never a partial result in place of a good one.
#pragma once

#include <fstream>
#include <string>

namespace seanav {

class AtomicFile {
 public:
  /// Opens "<path>.tmp<pid>" for writing. Throws DataError (core/csv.h) if it cannot.
  explicit AtomicFile(std::string path);
  /// Without Commit(): commits if the scope ends normally, discards the temporary file if it
  /// ends by an exception (std::uncaught_exceptions), so a throw mid-write keeps the old file.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, checks the stream and renames the file into place. Throws DataError on failure
  /// (the temporary file is then removed and the old file kept).
  void Commit();
  /// Drops the temporary file; the path keeps what it had.
  void Discard();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  int exceptions_ = 0;  // std::uncaught_exceptions() at construction
  bool done_ = false;
};

/// Writes `text` to `path` through an AtomicFile. Throws DataError.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace seanav
