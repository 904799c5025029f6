// Fuzz target of the TUM trajectory reader, ReadTumFile (core/tum.h). Documented: DataError.
// fuzz-sources: core/src/tum.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/core/tum.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "input.tum",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::fuzz::CallReader<seanav::DataError>([&] { (void)seanav::ReadTumFile(path); });
  return 0;
}
