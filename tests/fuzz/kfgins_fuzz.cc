// Fuzz target of the KF-GINS / OB_GINS text readers, logs::ReadKfGinsImu, ReadKfGinsGnss and
// ReadKfGinsNav (benchmarks/logs/kfgins.h; documented: DataError). The first input byte picks
// the reader and whether exact repeats are dropped; the rest is the file.
// fuzz-sources: benchmarks/logs/src/kfgins.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/logs/kfgins.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  namespace logs = seanav::logs;
  const int which = data[0] % 3;
  const logs::RepeatedRows repeated =
      (data[0] / 3) % 2 ? logs::RepeatedRows::kDropExact : logs::RepeatedRows::kRefuse;
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "input.txt",
                              std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1));
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    if (which == 0) {
      logs::KfGinsImuOptions o;
      o.repeated = repeated;
      (void)logs::ReadKfGinsImu(path, 2374, o);
    } else if (which == 1) {
      (void)logs::ReadKfGinsGnss(path, 2374, repeated);
    } else {
      (void)logs::ReadKfGinsNav(path, repeated);
    }
  });
  return 0;
}
