// Fuzz target of the raw IMU CSV reader and its mapping file, logs::ReadImuMapping and
// logs::ReadImuCsv (benchmarks/logs/imu_csv.h; documented: DataError). The input packs the
// mapping (first) and the log ("@@ imu.csv"), fuzz_util.h's SplitFiles; without a log part the
// mapping is tried on an empty log.
// fuzz-sources: benchmarks/logs/src/imu_csv.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/core/csv.h"
#include "seanav/logs/imu_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto files = seanav::fuzz::SplitFiles(
      std::string_view(reinterpret_cast<const char*>(data), size), "mapping.yaml");
  const std::string dir = seanav::fuzz::WriteFolder(files);
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    const seanav::logs::ImuCsvMapping m = seanav::logs::ReadImuMapping(dir + "/mapping.yaml");
    const seanav::logs::ImuCsv r = seanav::logs::ReadImuCsv(dir + "/imu.csv", m);
    (void)seanav::logs::ImuCsvReportLines(r.report);
  });
  return 0;
}
