// The RTKLIB .pos reader on small files written here: times (GPST calendar, week/TOW, UTC with
// leap seconds), the covariance rebuilt from signed square roots and turned to NED, velocity,
// the quality filter and sigma floor, and refusals naming line and column. Then the shared real
// drive log, if it is there.
#include "seanav/logs/rtklib_pos.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <string>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"

namespace seanav::logs {
namespace {

namespace fs = std::filesystem;

const char* kHeader =
    "% program   : RTKLIB ver.demo5\n"
    "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   "
    "sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio    vn(m/s)    ve(m/s)    vu(m/s)     sdvn    "
    "sdve    sdvu   sdvne   sdveu   sdvun\n";

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_pos_test_" + name + "_" + std::to_string(::getpid()) + ".pos");
  std::ofstream(p) << text;
  return p.string();
}

std::string Error(const std::string& text, const PosOptions& o = {}) {
  try {
    (void)ReadRtklibPos(Write("bad", text), o);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

const std::string kLine1 =
    "2025/07/08 19:34:18.499   40.0966268 -105.1474483  1601.4740   1  21   0.0200   0.0300   "
    "0.0500   0.0100  -0.0200   0.0150   0.00    0.0    0.0100  -0.0020   0.0090   0.0500   "
    "0.0600   0.0700   0.0000   0.0000   0.0000\n";

TEST(Gpst, CalendarAndWeekAgreeWithAnIndependentCount) {
  // 2025-07-08 19:34:18.499 is 16620 days after 1980-01-06 (Python's datetime, which counts no
  // leap seconds, like GPST): week 2374, 243258.499 s of week.
  const GpstNs t = GpstFromCalendar(2025, 7, 8, 19, 34, 18.499);
  EXPECT_EQ(t, GpstFromWeekSeconds(2374, 243258.499));
  EXPECT_EQ(t, (16620LL * 86400 + 70458) * kNsPerSecond + 499'000'000);
  EXPECT_EQ(GpstFromCalendar(1980, 1, 6, 0, 0, 0.0), 0);
  EXPECT_THROW(GpstFromCalendar(2023, 2, 29, 0, 0, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(GpstFromCalendar(2024, 2, 29, 0, 0, 0.0));
}

TEST(Gpst, LeapSecondsFollowBulletinC) {
  EXPECT_EQ(GpsUtcLeapSeconds(0), 0);
  EXPECT_EQ(GpsUtcLeapSeconds(GpstFromCalendar(1981, 6, 30, 23, 59, 59.0)), 0);
  EXPECT_EQ(GpsUtcLeapSeconds(GpstFromCalendar(1981, 7, 1, 0, 0, 0.0)), 1);
  EXPECT_EQ(GpsUtcLeapSeconds(GpstFromCalendar(2016, 12, 31, 12, 0, 0.0)), 17);
  EXPECT_EQ(GpsUtcLeapSeconds(GpstFromCalendar(2017, 1, 1, 0, 0, 0.0)), 18);
  EXPECT_EQ(GpsUtcLeapSeconds(GpstFromCalendar(2026, 12, 18, 0, 0, 0.0)), 18);
}

TEST(RtklibPos, PositionCovarianceAndVelocityInNed) {
  const PosFile p = ReadRtklibPos(Write("one", std::string(kHeader) + kLine1));
  ASSERT_EQ(p.epochs.size(), 1u);
  EXPECT_EQ(p.time_system, "GPST");
  EXPECT_TRUE(p.has_velocity);
  const PosEpoch& e = p.epochs[0];
  EXPECT_EQ(e.gpst, GpstFromWeekSeconds(2374, 243258.499));
  EXPECT_DOUBLE_EQ(e.fix.pos.lat, 40.0966268 * earth::kDegToRad);
  EXPECT_DOUBLE_EQ(e.fix.pos.lon, -105.1474483 * earth::kDegToRad);
  EXPECT_DOUBLE_EQ(e.fix.pos.h, 1601.474);
  EXPECT_EQ(e.quality, 1);
  EXPECT_EQ(e.satellites, 21);
  EXPECT_EQ(e.line, 3u);
  // The covariance in north, east, up from the signed square roots, then D = diag(1, 1, -1)
  // turns up into down: C_ned = D C_neu D.
  Eigen::Matrix3d neu;
  neu << 0.02 * 0.02, 0.01 * 0.01, 0.015 * 0.015,  //
      0.01 * 0.01, 0.03 * 0.03, -0.02 * 0.02,      //
      0.015 * 0.015, -0.02 * 0.02, 0.05 * 0.05;
  const Eigen::Matrix3d D = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_LT((e.fix.PositionCovariance() - D * neu * D).norm(), 1e-15);
  EXPECT_TRUE(e.fix.has_velocity);
  EXPECT_LT((e.fix.v_n - Eigen::Vector3d(0.01, -0.002, -0.009)).norm(), 1e-15);
  EXPECT_LT((e.fix.VelocityCovariance() -
             Eigen::Vector3d(0.05 * 0.05, 0.06 * 0.06, 0.07 * 0.07).asDiagonal().toDenseMatrix())
                .norm(),
            1e-15);
}

TEST(RtklibPos, WeekTowAndUtcFilesGiveTheSameGpst) {
  const std::string tow_line =
      "2374 243258.499" + kLine1.substr(std::string("2025/07/08 19:34:18.499").size());
  const PosFile a = ReadRtklibPos(Write("tow", std::string(kHeader) + tow_line));
  // The same instant in UTC: 18 s earlier on the clock.
  std::string utc_header = kHeader;
  utc_header.replace(utc_header.find("GPST"), 4, "UTC ");
  const std::string utc_line = "2025/07/08 19:34:00.499" + kLine1.substr(23);
  const PosFile b = ReadRtklibPos(Write("utc", utc_header + utc_line));
  EXPECT_EQ(b.time_system, "UTC");
  ASSERT_EQ(a.epochs.size(), 1u);
  ASSERT_EQ(b.epochs.size(), 1u);
  EXPECT_EQ(a.epochs[0].gpst, GpstFromWeekSeconds(2374, 243258.499));
  EXPECT_EQ(b.epochs[0].gpst, a.epochs[0].gpst);
}

TEST(RtklibPos, QualityFilterAndSigmaFloorAreCountedAndFloatFlagsRead) {
  std::string text = kHeader;
  // Q and ns as floats (some writers), a float solution, a single one, without velocity.
  const char* rows[] = {
      "2025/07/08 19:34:18.000 40.0 -105.0 1600.0 1.0000000 21.0000000 0.002 0.002 0.004 0 0 0 "
      "0 0",
      "2025/07/08 19:34:18.250 40.0 -105.0 1600.0 2 18 0.20 0.20 0.40 0 0 0 0 0",
      "2025/07/08 19:34:18.500 40.0 -105.0 1600.0 5 9 2.00 2.00 4.00 0 0 0 0 0"};
  for (const char* r : rows) text += std::string(r) + "\n";
  PosOptions o;
  o.quality = {1, 2};
  o.sigma_floor_pos_m = 0.01;
  const PosFile p = ReadRtklibPos(Write("q", text), o);
  EXPECT_FALSE(p.has_velocity);
  ASSERT_EQ(p.epochs.size(), 2u);
  EXPECT_EQ(p.dropped_quality, 1u);
  EXPECT_EQ(p.quality_counts.at(1), 1u);
  EXPECT_EQ(p.quality_counts.at(5), 1u);
  EXPECT_EQ(p.floored_pos, 1u);
  EXPECT_EQ(p.epochs[0].fix.sigma_pos, Eigen::Vector3d(0.01, 0.01, 0.01));
  EXPECT_EQ(p.epochs[1].fix.sigma_pos, Eigen::Vector3d(0.2, 0.2, 0.4));
  EXPECT_FALSE(p.epochs[0].fix.has_velocity);
}

// Found by rtklib_pos_fuzz: a year or GPS week far out overflowed the int64 ns of GPST
// (undefined behaviour) instead of being refused.
TEST(RtklibPos, TimesBeyondTheInt64SpanAreRefused) {
  const std::string h = kHeader;
  std::string e = Error(h + "4050/07/08" + kLine1.substr(10));
  EXPECT_NE(e.find(":3:1: the year 4050 is outside 1980 to 2179"), std::string::npos) << e;
  e = Error(h + "756236 243258.499" + kLine1.substr(23));
  EXPECT_NE(e.find(":3:1: expected a GPS week in [0, 10434]"), std::string::npos) << e;
  // The last week and year taken: week 10434 holds 2179-12-31 (Python's datetime: 73043 days
  // after 1980-01-06).
  EXPECT_EQ(Error(h + "10434 0.000" + kLine1.substr(23)), "");
  EXPECT_EQ(GpstFromCalendar(2179, 12, 31, 0, 0, 0.0), 73043LL * 86400 * kNsPerSecond);
  EXPECT_THROW(GpstFromCalendar(1979, 12, 31, 0, 0, 0.0), std::invalid_argument);
}

TEST(RtklibPos, BadInputIsRefusedWithLineAndColumn) {
  const std::string h = kHeader;
  std::string e =
      Error(h + "2025/07/08 19:34:18.499 40.09x -105.1 1601 1 21 0.02 0.03 0.05 0 0 0 0 0\n");
  EXPECT_NE(e.find(":3:25: latitude: expected a number, got '40.09x'"), std::string::npos) << e;
  e = Error(h + "2025/07/08 19:34:18.499 40.0 -105.1 1601 1 21 0.02 0.03\n");
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 13 fields after the time"), std::string::npos) << e;
  e = Error(h + kLine1 + kLine1);
  EXPECT_NE(e.find(":4:1: the time does not increase"), std::string::npos) << e;
  e = Error(h + "2025/02/30 19:34:18.499" + kLine1.substr(23));
  EXPECT_NE(e.find("not a date"), std::string::npos) << e;
  e = Error("%  GPST  x-ecef(m) y-ecef(m) z-ecef(m) Q ns\n");
  EXPECT_NE(e.find(":1: positions in ECEF"), std::string::npos) << e;
  e = Error(kLine1);
  EXPECT_NE(e.find("before the header"), std::string::npos) << e;
  // A correlation beyond 1: sdne^2 larger than sdn sde.
  e = Error(h + "2025/07/08 19:34:18.499 40.0 -105.1 1601 1 21 0.01 0.01 0.05 0.02 0 0 0 0\n");
  EXPECT_NE(e.find("not a covariance"), std::string::npos) << e;
  e = Error(h + "2025/07/08 19:34:18.499 40.0 -105.1 1601 1 21 0 0.01 0.05 0 0 0 0 0\n");
  EXPECT_NE(e.find("a zero sigma (set a sigma floor)"), std::string::npos) << e;
  try {
    (void)ReadRtklibPos("/nonexistent/x.pos");
    ADD_FAILURE();
  } catch (const DataError& x) {
    EXPECT_NE(std::string(x.what()).find("cannot open"), std::string::npos);
  }
}

TEST(RtklibPos, TheSharedDriveLog) {
  const std::string path =
      std::string(SEANAV_SOURCE_DIR) + "/../shared/data/rtklibexplorer_drive/gnss_1934_sf.pos";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent (not ours to commit): skipped";
  const PosFile p = ReadRtklibPos(path);
  // Its README: 4 Hz, 2,197 epochs, almost all RTK-fixed, with velocities; first epoch
  // 2025/07/08 19:34:18.499 GPST.
  EXPECT_EQ(p.time_system, "GPST");
  EXPECT_TRUE(p.has_velocity);
  ASSERT_EQ(p.epochs.size(), 2197u);
  EXPECT_EQ(p.epochs.front().gpst, GpstFromCalendar(2025, 7, 8, 19, 34, 18.499));
  EXPECT_GT(p.quality_counts.at(1), 2000u);
  const double span = NsToSeconds(p.epochs.back().gpst - p.epochs.front().gpst);
  EXPECT_NEAR(span / (p.epochs.size() - 1), 0.25, 0.01);
}

}  // namespace
}  // namespace seanav::logs
