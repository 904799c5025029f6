// Fuzz target of the import config and the import itself, logs::ReadImportConfig and
// logs::ImportLog (benchmarks/logs/import.h; documented: DataError). The input packs the
// config (first) and the files it may name ("@@ map.yaml", "@@ imu.csv", "@@ imu.tag",
// "@@ sol.pos"; fuzz_util.h's SplitFiles), so a fuzzed config reaches the readers behind it.
// fuzz-sources: benchmarks/logs/src/import.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/logs/import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto files = seanav::fuzz::SplitFiles(
      std::string_view(reinterpret_cast<const char*>(data), size), "import.yaml");
  const std::string dir = seanav::fuzz::WriteFolder(files);
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    seanav::logs::ImportConfig c = seanav::logs::ReadImportConfig(dir + "/import.yaml");
    c.log_dir.clear();  // never outside the harness's folder
    seanav::logs::ImportReport rep;
    (void)seanav::logs::ImportLog(c, &rep);
    (void)rep.Lines();
  });
  return 0;
}
