// The strict YAML reader (core/internal/seanav/internal/yaml_reader.h) on documents it must
// refuse with its own error naming the file and line, never with yaml-cpp's exceptions: the
// inputs yaml_reader_fuzz found (tests/fuzz, docs/testing.md).
#include "seanav/internal/yaml_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "seanav/core/csv.h"

namespace seanav::internal {
namespace {

using ::testing::HasSubstr;
using Reader = YamlReader<DataError>;

// The message of the DataError f throws ("no error" if none; yaml-cpp's own exceptions escape
// and fail the test).
template <typename F>
std::string Error(F f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlReader, OptionalKeysOfANonMappingAreRefused) {
  const Reader r("x.yaml");
  const YAML::Node root = YAML::Load("a: 1\nb: 2.5\n");
  const YAML::Node scalar = root["a"];
  // Absent keys give the default in a mapping...
  EXPECT_EQ(r.Number(root, "c", "m", 7.0), 7.0);
  EXPECT_EQ(r.Number(root, "b", "m", 7.0), 2.5);
  EXPECT_EQ(r.String(root, "c", "m", false), "");
  // ...and, asked of a scalar, yaml-cpp threw YAML::BadSubscript: now the reader's error.
  EXPECT_EQ(Error([&] { (void)r.Number(scalar, "b", "m", 1.0); }),
            "x.yaml:1: m: expected a mapping");
  EXPECT_EQ(Error([&] { (void)r.Vec3(scalar, "v", "m", Eigen::Vector3d::Zero()); }),
            "x.yaml:1: m: expected a mapping");
  EXPECT_EQ(Error([&] { (void)r.String(scalar, "s", "m", false); }),
            "x.yaml:1: m: expected a mapping");
  EXPECT_EQ(Error([&] { (void)r.Bool(scalar, "f", "m", false); }),
            "x.yaml:1: m: expected a mapping");
}

TEST(YamlReader, KeysThatAreNotNamesAreRefused) {
  const Reader r("x.yaml");
  // A list as a key ("? [a]: 1"): yaml-cpp threw YAML::TypedBadConversion on as<std::string>.
  const YAML::Node root = YAML::Load("a: 1\n[b, c]: 2\n");
  EXPECT_EQ(Error([&] { r.Keys(root, "m", {"a"}); }),
            "x.yaml:2: m: expected a key name, got a list or a mapping");
  EXPECT_EQ(Error([&] { (void)r.NamedNumbers(root, "p"); }),
            "x.yaml:2: p: expected a key name, got a list or a mapping");
  EXPECT_EQ(Error([&] { r.Keys(YAML::Load("a: 1\nd: 2\n"), "m", {"a"}); }),
            "x.yaml:2: m: unknown key 'd' (expected one of: a)");
}

}  // namespace
}  // namespace seanav::internal
