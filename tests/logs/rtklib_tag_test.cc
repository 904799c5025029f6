// The RTKLIB time-tag reader on binary files written here (start time, ticks, offsets, a tick
// wrapping past 2^32, refusals with their byte), then the shared drive log's tag file.
#include "seanav/logs/rtklib_tag.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "seanav/core/csv.h"

namespace seanav::logs {
namespace {

namespace fs = std::filesystem;

void Put32(std::string* s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void PutF64(std::string* s, double d) {
  std::uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  for (int i = 0; i < 8; ++i) s->push_back(static_cast<char>((u >> (8 * i)) & 0xff));
}

// 1752003261 s after 1970-01-01 is 2025-07-08 19:34:21 (Python: calendar.timegm), counted
// without leap seconds as the tag file's GPST is.
std::string TagFile(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& blocks,
                    const std::string& header = "TIMETAG RTKLIB demo5") {
  std::string s = header;
  s.resize(60, '\0');
  Put32(&s, 1132621244u);
  Put32(&s, 1752003261u);
  PutF64(&s, 0.854);
  for (const auto& [tick, offset] : blocks) {
    Put32(&s, tick);
    Put32(&s, offset);
  }
  return s;
}

std::string Write(const std::string& name, const std::string& bytes) {
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_tag_test_" + name + "_" + std::to_string(::getpid()) + ".tag");
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

std::string Error(const std::string& bytes) {
  try {
    (void)ReadRtklibTag(Write("bad", bytes));
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(RtklibTag, StartTicksAndOffsets) {
  const TimeTagFile f = ReadRtklibTag(Write("ok", TagFile({{131, 37}, {146, 99}, {162, 180}})));
  EXPECT_EQ(f.header, "TIMETAG RTKLIB demo5");
  EXPECT_EQ(f.tick_f, 1132621244u);
  const GpstNs start = GpstFromCalendar(2025, 7, 8, 19, 34, 21.854);
  EXPECT_EQ(f.start, start);
  ASSERT_EQ(f.tags.size(), 3u);
  EXPECT_EQ(f.tags[1].tick_ms, 146u);
  EXPECT_EQ(f.tags[1].offset, 99u);
  EXPECT_EQ(f.tags[1].gpst, start + 146'000'000);
  // The time by which a byte had been written: the first tag reaching it.
  EXPECT_EQ(f.GpstAtOffset(0), start + 131'000'000);
  EXPECT_EQ(f.GpstAtOffset(99), start + 146'000'000);
  EXPECT_EQ(f.GpstAtOffset(100), start + 162'000'000);
  EXPECT_THROW(f.GpstAtOffset(181), std::out_of_range);
}

TEST(RtklibTag, TicksAndOffsetsUnwrapPastTwoToThe32) {
  const TimeTagFile f = ReadRtklibTag(Write("wrap", TagFile({{0xfffffff0u, 100}, {0x10u, 200}})));
  ASSERT_EQ(f.tags.size(), 2u);
  EXPECT_EQ(f.tags[1].tick_ms, 0x100000010ULL);
  EXPECT_EQ(f.tags[1].gpst - f.tags[0].gpst, 32'000'000);  // 32 ms later
}

TEST(RtklibTag, BadFilesAreRefusedWithTheirByte) {
  EXPECT_NE(Error("TIMETAG").find("ends inside its 76-byte header"), std::string::npos);
  EXPECT_NE(Error(TagFile({}, "NOTATAG")).find("byte 0: expected the header 'TIMETAG"),
            std::string::npos);
  std::string partial = TagFile({{1, 2}});
  partial += "abc";
  const std::string e = Error(partial);
  EXPECT_NE(e.find("byte 84: 3 trailing bytes: a partial 8-byte block"), std::string::npos) << e;
  EXPECT_NE(
      Error(TagFile({{10, 5}, {20, 4}})).find("byte 84: the tick or the byte offset goes back"),
      std::string::npos);
}

TEST(RtklibTag, TheSharedDriveLog) {
  const std::string path =
      std::string(SEANAV_SOURCE_DIR) + "/../shared/data/rtklibexplorer_drive/imu_1934.csv.tag";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent (not ours to commit): skipped";
  const TimeTagFile f = ReadRtklibTag(path);
  // Its README: start GPST 2025-07-08 19:34:21.854.
  EXPECT_EQ(f.start, GpstFromCalendar(2025, 7, 8, 19, 34, 21.854));
  EXPECT_EQ(f.tags.size(), 37632u);
  EXPECT_EQ(f.tags.front().tick_ms, 131u);
}

}  // namespace
}  // namespace seanav::logs
