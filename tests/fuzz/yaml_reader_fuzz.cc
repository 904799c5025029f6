// Fuzz target of the strict YAML reader every seanav YAML file goes through
// (core/internal/seanav/internal/yaml_reader.h): each of its accessors on the nodes of any YAML
// document. A document yaml-cpp cannot parse is refused before the reader (as the readers do,
// naming the line). Documented: the reader's Error type (DataError here).
// fuzz-sources: core/internal/seanav/internal/yaml_reader.h
// fuzz-seeds: data/scenarios data/suites
// fuzz-dict: tests/fuzz/dict/yaml.dict
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "seanav/core/csv.h"
#include "seanav/internal/yaml_reader.h"

namespace {

using Reader = seanav::internal::YamlReader<seanav::DataError>;

// Every accessor on one mapping, each refusal caught on its own so the later ones run too.
void Visit(const Reader& r, const YAML::Node& map, int depth) {
  using seanav::DataError;
  using seanav::fuzz::CallReader;
  CallReader<DataError>([&] { r.Keys(map, "m", {"a", "b", "c", "v", "s", "f", "n"}); });
  CallReader<DataError>([&] { (void)r.Number(map, "a", "m"); });
  CallReader<DataError>([&] { (void)r.Number(map, "b", "m", 1.0); });
  CallReader<DataError>([&] { (void)r.Vec3(map, "v", "m"); });
  CallReader<DataError>([&] { (void)r.Vec3(map, "c", "m", Eigen::Vector3d::Zero()); });
  CallReader<DataError>([&] { (void)r.String(map, "s", "m"); });
  CallReader<DataError>([&] { (void)r.String(map, "c", "m", false); });
  CallReader<DataError>([&] { (void)r.Bool(map, "f", "m", false); });
  CallReader<DataError>([&] { (void)r.NamedNumbers(map, "m"); });
  CallReader<DataError>([&] { (void)r.Get(map, "n", "m"); });
  CallReader<DataError>([&] { (void)r.ToNumber(map, "m"); });
  if (depth < 4 && (map.IsMap() || map.IsSequence()))
    for (const auto& kv : map) Visit(r, map.IsMap() ? kv.second : YAML::Node(kv), depth + 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const YAML::ParserException&) {
    return 0;
  }
  Visit(Reader("input.yaml"), root, 0);
  return 0;
}
