// Fuzz target of the RTKLIB time-tag reader, logs::ReadRtklibTag (benchmarks/logs/rtklib_tag.h;
// documented: DataError), and of TimeTagFile::GpstAtOffset on the tags read (documented:
// std::out_of_range past the last tag).
// fuzz-sources: benchmarks/logs/src/rtklib_tag.cc
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/logs/rtklib_tag.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "input.tag",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    const seanav::logs::TimeTagFile f = seanav::logs::ReadRtklibTag(path);
    for (std::uint64_t offset : {std::uint64_t{0}, std::uint64_t{size}, ~std::uint64_t{0}})
      seanav::fuzz::CallReader<std::out_of_range>([&] { (void)f.GpstAtOffset(offset); });
  });
  return 0;
}
