// Fuzz target of the accuracy baselines reader, bench::ReadBaselines (benchmarks/bench/
// baselines.h). Documented: std::runtime_error (yaml-cpp's exceptions, which derive from it,
// excepted: fuzz_util.h).
// fuzz-sources: benchmarks/bench/src/baselines.cc
// fuzz-seeds: data/baselines
// fuzz-dict: tests/fuzz/dict/yaml.dict
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/bench/baselines.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "baselines.yaml",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::fuzz::CallReader<std::runtime_error>([&] { (void)seanav::bench::ReadBaselines(path); });
  return 0;
}
