// Fuzz target of the RTKLIB solution reader, logs::ReadRtklibPos (benchmarks/logs/rtklib_pos.h),
// with the default options and with a quality filter and sigma floors. Documented: DataError.
// fuzz-sources: benchmarks/logs/src/rtklib_pos.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/logs/rtklib_pos.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "input.pos",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::logs::PosOptions filtered;
  filtered.quality = {1, 2};
  filtered.sigma_floor_pos_m = 0.01;
  filtered.sigma_floor_vel_m_s = 0.005;
  for (const seanav::logs::PosOptions& o : {seanav::logs::PosOptions{}, filtered})
    seanav::fuzz::CallReader<seanav::DataError>(
        [&] { (void)seanav::logs::ReadRtklibPos(path, o); });
  return 0;
}
