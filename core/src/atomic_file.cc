#include "seanav/core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <exception>

#include "seanav/core/csv.h"

namespace seanav {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      tmp_(path_ + ".tmp" + std::to_string(::getpid())),
      exceptions_(std::uncaught_exceptions()) {
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) throw DataError(path_ + ": cannot create (" + tmp_ + ")");
}

AtomicFile::~AtomicFile() {
  if (done_) return;
  if (std::uncaught_exceptions() > exceptions_) {
    Discard();
    return;
  }
  try {
    Commit();
  } catch (...) {  // a destructor must not throw: the old file stays, the temporary is gone
  }
}

void AtomicFile::Commit() {
  if (done_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || !out_) {
    Discard();
    throw DataError(path_ + ": write failed (disk full?); the previous file, if any, is kept");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    Discard();
    throw DataError(path_ + ": cannot rename " + tmp_ + " onto it");
  }
  done_ = true;
}

void AtomicFile::Discard() {
  if (done_) return;
  out_.close();
  std::remove(tmp_.c_str());
  done_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.Commit();
}

}  // namespace seanav
