// Fuzz target of the estimator options file (`seanav-run --options`, `seanav-bench`): the file
// read by app::ReadOptionsFile (benchmarks/tools/app_common.h; documented: DataError), then its
// values given to every registered estimator, which checks names and values (MakeEstimator,
// solvers/estimator.h; documented: std::invalid_argument).
// fuzz-sources: benchmarks/tools/app_common.h solvers/src/options.cc
// fuzz-dict: tests/fuzz/dict/yaml.dict
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "app_common.h"
#include "fuzz_util.h"
#include "seanav/solvers/estimator.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      seanav::fuzz::WriteFile(seanav::fuzz::TempDir() / "options.yaml",
                              std::string_view(reinterpret_cast<const char*>(data), size));
  seanav::OptionValues values;
  bool read = false;
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    values = seanav::app::ReadOptionsFile(path, "eskf");
    read = true;
  });
  if (!read) return 0;
  for (const seanav::EstimatorInfo& e : seanav::Estimators())
    seanav::fuzz::CallReader<std::invalid_argument>(
        [&] { (void)seanav::MakeEstimator(e.name, values); });
  return 0;
}
