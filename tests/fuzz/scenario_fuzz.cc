// Fuzz target of the scenario reader, sim::LoadScenario (benchmarks/sim/scenario.h), on the
// strict YAML reader of core/internal. Documented: sim::ScenarioError.
// fuzz-sources: benchmarks/sim/src/scenario.cc
// fuzz-seeds: data/scenarios
// fuzz-dict: tests/fuzz/dict/yaml.dict
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "scenario.yaml",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::fuzz::CallReader<seanav::sim::ScenarioError>(
      [&] { (void)seanav::sim::LoadScenario(path); });
  return 0;
}
