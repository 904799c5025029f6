// Fuzz target of the data set reader, ReadDataset (core/dataset.h; with it core's CsvReader and
// ParseTime), and of the simulator's records in dataset.yaml, sim::ReadProvenance. The input is
// a packed folder (fuzz_util.h, SplitFiles): dataset.yaml, then "@@ imu.csv", "@@ gnss.csv",
// "@@ truth.csv" and series CSVs. Documented: DataError.
// fuzz-sources: core/src/dataset.cc core/src/csv.cc benchmarks/sim/src/provenance.cc
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "seanav/core/dataset.h"
#include "seanav/sim/provenance.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = seanav::fuzz::WriteFolder(seanav::fuzz::SplitFiles(
      std::string_view(reinterpret_cast<const char*>(data), size), "dataset.yaml"));
  seanav::fuzz::CallReader<seanav::DataError>([&] {
    const seanav::Dataset d = seanav::ReadDataset(dir);
    (void)seanav::sim::ReadProvenance(d.info);
  });
  return 0;
}
