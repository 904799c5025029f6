// Fuzz target of the benchmark suite reader, bench::LoadSuite (benchmarks/bench/suite.h), with
// the shipped scenarios (data/scenarios) to name. Documented: bench::SuiteError.
// fuzz-sources: benchmarks/bench/src/suite.cc
// fuzz-seeds: data/suites
// fuzz-dict: tests/fuzz/dict/yaml.dict
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/bench/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "suite.yaml",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::fuzz::CallReader<seanav::bench::SuiteError>([&] {
    (void)seanav::bench::LoadSuite(path, {std::string(SEANAV_SOURCE_DIR) + "/data/scenarios"});
  });
  return 0;
}
