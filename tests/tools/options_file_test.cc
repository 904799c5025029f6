// The estimator options file (`seanav-run --options`, benchmarks/tools/app_common.h): what
// options_fuzz found (tests/fuzz, docs/testing.md) must be a DataError naming file and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app_common.h"

namespace seanav::app {
namespace {

namespace fs = std::filesystem;

std::string Error(const std::string& text) {
  const std::string p = (fs::temp_directory_path() /
                         ("seanav_options_file_test_" + std::to_string(::getpid()) + ".yaml"))
                            .string();
  std::ofstream(p) << text;
  try {
    (void)ReadOptionsFile(p, "eskf");
  } catch (const DataError& e) {
    return std::string(e.what()).substr(p.size());
  }
  return "no error";
}

TEST(OptionsFile, AKeyThatIsNotANameIsRefusedWithTheLine) {
  // A list as an option name: yaml-cpp's TypedBadConversion escaped, naming no file.
  EXPECT_EQ(Error("joseph: false\n[a, b]: 1\n"),
            ":2: expected an option name, got a list or a mapping");
  EXPECT_EQ(Error("estimator: eskf\noptions:\n  {a: 1}: 2\n"),
            ":3: expected an option name, got a list or a mapping");
  EXPECT_EQ(Error("joseph: [1, 2]\n"), ":1: option 'joseph': expected a single value");
  EXPECT_EQ(Error("joseph: false\nupdates: true\n"), "no error");
}

}  // namespace
}  // namespace seanav::app
