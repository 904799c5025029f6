// Importing a log (logs/import.h) on a small log written here: an upside-down, reversed chip
// whose rows must come out level in the body frame, a GPST start with a -0.125 s offset, GNSS
// epochs before, inside and after the IMU's span and of two quality flags, the lever arms, the
// levelled initial attitude and the IMU position moved from the antenna. Then the shared drive
// log, if it is there.
#include "seanav/logs/import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/so3.h"

namespace seanav::logs {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

fs::path Dir() {
  const fs::path d =
      fs::temp_directory_path() / ("seanav_import_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void Write(const std::string& name, const std::string& text) {
  std::ofstream(Dir() / name, std::ios::binary) << text;
}

// The body rates and specific force of the synthetic log, and the chip's mounting: turned by
// roll 180 and yaw 180 deg, so sensor = diag(-1, 1, -1) body.
// Row i's body rate (rad/s): it varies, since a row equal to the one before is a repeat.
Eigen::Vector3d W_b(int i) { return Eigen::Vector3d(0.01, 0.02, 0.03 + 1e-3 * (i % 7)); }
const double kG = 9.80665;

void WriteLog() {
  Write("map.yaml",
        "fields: 7\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: g}\n"
        "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  std::string csv;
  char line[200];
  for (int i = 0; i < 500; ++i) {
    // f_b = (0, 0, -g) (level) is (0, 0, +1 g) in the sensor; w_s = (-wx, wy, -wz).
    const Eigen::Vector3d w = W_b(i);
    std::snprintf(line, sizeof line, "0,0,1,%.17g,%.17g,%.17g,%d\n", -w.x() / kDeg, w.y() / kDeg,
                  -w.z() / kDeg, 5000 + 10 * i);
    csv += line;
    if (i == 10) {  // a repeated row, 8 ms later
      std::snprintf(line, sizeof line, "0,0,1,%.17g,%.17g,%.17g,%d\n", -w.x() / kDeg, w.y() / kDeg,
                    -w.z() / kDeg, 5000 + 10 * i + 8);
      csv += line;
    }
  }
  Write("imu.csv", csv);
  std::string pos =
      "% program   : RTKLIB ver.demo5\n"
      "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   "
      "sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  // 4 Hz from 19:34:21.499 to 19:34:26.999; the IMU spans 21.729 .. 26.719 after the offset.
  for (int k = 0; k < 23; ++k) {
    const double s = 21.499 + 0.25 * k;
    const int q = (k == 5) ? 5 : 1;  // one single-point epoch among the fixed ones
    std::snprintf(line, sizeof line,
                  "2025/07/08 19:34:%06.3f   40.0966268 -105.1474483  1601.4740   %d  21   "
                  "0.0200   0.0300   0.0500   0.0000   0.0000   0.0000   0.00    0.0\n",
                  s, q);
    pos += line;
  }
  Write("sol.pos", pos);
}

std::string Config(const std::string& extra_imu = "") {
  return "name: synthetic\n"
         "imu:\n"
         "  file: imu.csv\n"
         "  mapping: map.yaml\n"
         "  start_gpst: \"2025-07-08 19:34:21.854\"\n"
         "  time_offset_s: -0.125\n" +
         extra_imu +
         "  noise: {gyro_noise_rad_s_sqrt_hz: 1e-4, accel_noise_m_s2_sqrt_hz: 1e-3,\n"
         "          gyro_bias_rw_rad_s2_sqrt_hz: 1e-6, accel_bias_rw_m_s3_sqrt_hz: 1e-4,\n"
         "          gyro_bias_sigma_rad_s: 1e-3, accel_bias_sigma_m_s2: 0.05}\n"
         "mounting:\n"
         "  sensor_to_body_deg: [[180, 0, 180]]\n"
         "  imu_m: [0, 0, -0.5]\n"
         "  antenna_m: [1, 0, -0.5]\n"
         "gnss: {file: sol.pos, quality: [1]}\n"
         "initial: {yaw_deg: 90, level_s: 1}\n";
}

TEST(Import, SyntheticLogBecomesALevelBodyFrameDataSet) {
  WriteLog();
  Write("import.yaml", Config());
  const ImportConfig c = ReadImportConfig((Dir() / "import.yaml").string());
  ImportReport rep;
  const Dataset d = ImportLog(c, &rep);

  // Time: t = 0 is the first row's GPST after the offset.
  EXPECT_EQ(rep.epoch_gpst,
            GpstFromCalendar(2025, 7, 8, 19, 34, 21.854) - 125 * kNsPerSecond / 1000);
  EXPECT_EQ(FormatGpst(rep.epoch_gpst).substr(0, 23), "2025-07-08 19:34:21.729");
  EXPECT_EQ(rep.imu.repeated, 1u);
  ASSERT_EQ(d.imu.size(), 499u);  // 500 kept, the first is t = 0
  EXPECT_EQ(d.imu.front().t, 10'000'000);
  EXPECT_EQ(d.imu.back().t, 4'990'000'000);
  for (std::size_t k = 0; k < d.imu.size(); ++k) {
    const ImuSample& s = d.imu[k];  // the CSV's row k + 1 (the repeat is gone)
    EXPECT_NEAR((s.w_b - W_b(static_cast<int>(k) + 1)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((s.f_b - Eigen::Vector3d(0, 0, -kG)).norm(), 0.0, 1e-12);
  }
  // GNSS: 23 read, one Q5 dropped; 21.499 before the IMU; 26.749, 26.999 after it.
  EXPECT_EQ(rep.gnss_read, 23u);
  EXPECT_EQ(rep.gnss_quality_dropped, 1u);
  EXPECT_EQ(rep.gnss_before_imu, 1u);
  EXPECT_EQ(rep.gnss_after_imu, 2u);
  ASSERT_EQ(d.gnss.size(), 19u);
  EXPECT_EQ(d.gnss.front().t, 20'000'000);  // 21.749 - 21.729
  EXPECT_NEAR(d.info.gnss.rate_hz, 4.0, 1e-9);
  EXPECT_EQ(d.info.gnss.lever_arm_b, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(d.info.model, "real");
  EXPECT_TRUE(d.truth.empty());

  // Initial attitude: level (roll, pitch 0) with the configured yaw.
  const so3::EulerZYX<double> e = so3::EulerFromMatrix(d.info.initial.q_nb.toRotationMatrix());
  EXPECT_NEAR(e.roll, 0.0, 1e-12);
  EXPECT_NEAR(e.pitch, 0.0, 1e-12);
  EXPECT_NEAR(e.yaw, 90 * kDeg, 1e-12);
  // Heading east, the antenna 1 m ahead of the IMU: the IMU lies 1 m west of the antenna.
  const earth::Geodetic ant{40.0966268 * kDeg, -105.1474483 * kDeg, 1601.4740};
  const Eigen::Vector3d ned = earth::LocalNed(ant).ToNed(d.info.initial.pos);
  EXPECT_NEAR((ned - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-6) << ned.transpose();

  // The data set's files round-trip with the import's record.
  const fs::path out = Dir() / "dataset";
  fs::remove_all(out);
  WriteDataset(d, out.string());
  const Dataset back = ReadDataset(out.string());
  EXPECT_EQ(back.imu.size(), d.imu.size());
  EXPECT_EQ(back.gnss.size(), d.gnss.size());
  ASSERT_EQ(back.info.records.size(), 1u);
  EXPECT_EQ(back.info.records[0].path, "import");
  EXPECT_NE(back.info.records[0].yaml.find("imu_repeated_dropped: 1"), std::string::npos)
      << back.info.records[0].yaml;
}

// A car that stands for 2 s, then sets off along a straight line of course `course_deg` at
// 2 m/s^2 (along its body x, or against it if `backwards`), into imu_go.csv and sol_go.pos; or
// never moves if `still`; or, if `cruising`, moves at a constant 3 m/s from before the start.
void WriteSetOffLog(double course_deg, bool backwards, bool still = false, bool cruising = false) {
  const double a = still || cruising ? 0.0 : 2.0, t_go = 2.0;
  const double f_x = backwards ? -a : a;  // body forward specific force while it accelerates
  std::string csv;
  char line[200];
  for (int i = 0; i < 500; ++i) {
    const double t = 0.01 * i;  // on the data set's base: the first row is t = 0
    const Eigen::Vector3d w = W_b(i);
    const double fx = t > t_go ? f_x : 0.0;
    // sensor = diag(-1, 1, -1) body; the accelerometers in g.
    std::snprintf(line, sizeof line, "%.17g,0,1,%.17g,%.17g,%.17g,%d\n", -fx / kG, -w.x() / kDeg,
                  w.y() / kDeg, -w.z() / kDeg, 5000 + 10 * i);
    csv += line;
  }
  Write("imu_go.csv", csv);
  std::string pos =
      "% program   : RTKLIB ver.demo5\n"
      "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   "
      "sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  const earth::Geodetic p0{40.0966268 * kDeg, -105.1474483 * kDeg, 1601.474};
  const earth::RadiiT<double> rad = earth::Radii(p0.lat);
  for (int k = 0; k < 23; ++k) {
    const double sow = 21.499 + 0.25 * k;
    const double t = sow - 21.729;  // on the data set's base
    const double dist = cruising   ? 3.0 * (t + 1.0)
                        : t > t_go ? 0.5 * a * (t - t_go) * (t - t_go)
                                   : 0.0;
    const double lat = p0.lat + dist * std::cos(course_deg * kDeg) / (rad.meridian + p0.h);
    const double lon = p0.lon + dist * std::sin(course_deg * kDeg) /
                                    ((rad.prime_vertical + p0.h) * std::cos(p0.lat));
    std::snprintf(line, sizeof line,
                  "2025/07/08 19:34:%06.3f   %.10f %.10f  1601.4740   1  21   "
                  "0.0100   0.0100   0.0100   0.0000   0.0000   0.0000   0.00    0.0\n",
                  sow, lat / kDeg, lon / kDeg);
    pos += line;
  }
  Write("sol_go.pos", pos);
}

std::string SetOffConfig() {
  std::string c = Config();
  c.replace(c.find("imu.csv"), 7, "imu_go.csv");
  c.replace(c.find("sol.pos"), 7, "sol_go.pos");
  c.replace(c.find("yaw_deg: 90"), 11, "yaw_deg: first_course");
  return c;
}

TEST(Import, FirstCourseGivesTheYawOfTheFirstMetresAndTurnsItForAReversingStart) {
  Write("map.yaml",
        "fields: 7\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: g}\n"
        "gyro: {columns: [4, 5, 6], unit: deg/s}\n");
  Write("import_go.yaml", SetOffConfig());
  for (const bool backwards : {false, true}) {
    WriteSetOffLog(30.0, backwards);
    const ImportConfig c = ReadImportConfig((Dir() / "import_go.yaml").string());
    EXPECT_TRUE(c.initial_yaw_first_course);
    ImportReport rep;
    const Dataset d = ImportLog(c, &rep);
    ASSERT_TRUE(rep.first_course.used);
    // 2 m at 2 m/s^2 from 2 s: at 3.41 s, the first fix after it at 3.521 s.
    EXPECT_NEAR(rep.first_course.t_s, 3.521, 1e-3);
    EXPECT_NEAR(rep.first_course.course_deg, 30.0, 1e-3);
    EXPECT_EQ(rep.first_course.backwards, backwards);
    EXPECT_TRUE(rep.first_course.direction_known);
    // The IMU's forward velocity from the last fix within 0.2 m (at 2.271 s, 0.07 m out) to
    // that fix: 2 m/s^2 x (3.521 - 2.271) s, backwards negative.
    EXPECT_NEAR(rep.first_course.set_off_s, 2.271, 1e-3);
    EXPECT_NEAR(rep.first_course.imu_forward_m_s, (backwards ? -2.0 : 2.0) * 1.25, 0.02);
    const double yaw = backwards ? -150.0 : 30.0;
    EXPECT_NEAR(rep.first_course.yaw_deg, yaw, 1e-3);
    const so3::EulerZYX<double> e = so3::EulerFromMatrix(d.info.initial.q_nb.toRotationMatrix());
    EXPECT_NEAR(e.yaw, yaw * kDeg, 1e-5);
    const auto lines = rep.Lines();
    bool said = false;
    for (const std::string& l : lines)
      said = said || (l.find("initial yaw") != std::string::npos &&
                      l.find(backwards ? "backwards" : "forwards") != std::string::npos);
    EXPECT_TRUE(said);
  }
  // Already moving at a constant speed at the start: the IMU gains nothing, so it cannot tell
  // the direction; forwards is assumed and said.
  WriteSetOffLog(30.0, false, false, true);
  {
    ImportReport rep;
    ImportLog(ReadImportConfig((Dir() / "import_go.yaml").string()), &rep);
    EXPECT_NEAR(rep.first_course.course_deg, 30.0, 1e-3);
    EXPECT_FALSE(rep.first_course.direction_known);
    EXPECT_FALSE(rep.first_course.backwards);
    EXPECT_NEAR(rep.first_course.yaw_deg, 30.0, 1e-3);
    bool said = false;
    for (const std::string& l : rep.Lines())
      said = said || l.find("forwards assumed") != std::string::npos;
    EXPECT_TRUE(said);
  }
  // A platform that never moves 2 m has no first course: an error that says so.
  WriteSetOffLog(30.0, false, true);
  try {
    ImportLog(ReadImportConfig((Dir() / "import_go.yaml").string()), nullptr);
    ADD_FAILURE() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("never moves 2"), std::string::npos) << e.what();
  }
}

void Put32(std::string* s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

TEST(Import, ArrivalTimingUsesTheTagsByteOffsetsWithCrLfStripped) {
  WriteLog();
  // The stream as logged had "\r\n" line ends; the CSV has "\n". Every row arrives 150 ms
  // after its tick time from the tag's start: a tag at each row's end, in stream bytes.
  std::ifstream in(Dir() / "imu.csv");
  std::string tag = "TIMETAG RTKLIB demo5";
  tag.resize(60, '\0');
  Put32(&tag, 7u);
  Put32(&tag, 1752003261u);  // 2025-07-08 19:34:21 without leap seconds (Python calendar.timegm)
  std::uint64_t f = 0;
  const double frac = 0.854;
  std::memcpy(&f, &frac, 8);
  for (int i = 0; i < 8; ++i) tag.push_back(static_cast<char>((f >> (8 * i)) & 0xff));
  std::string line;
  std::uint64_t bytes = 0;
  long first_tick = -1;
  while (std::getline(in, line)) {
    bytes += line.size() + 2;
    const long tick = std::stol(line.substr(line.rfind(',') + 1));
    if (first_tick < 0) first_tick = tick;
    Put32(&tag, static_cast<std::uint32_t>(tick - first_tick + 150));
    Put32(&tag, static_cast<std::uint32_t>(bytes));
  }
  Write("imu.csv.tag", tag);
  std::string cfg = Config("  timing: arrival\n");
  const std::size_t at = cfg.find("  start_gpst");
  cfg.replace(at, cfg.find('\n', at) + 1 - at, "  tag: imu.csv.tag\n");
  Write("import_arrival.yaml", cfg);
  ImportReport rep;
  (void)ImportLog(ReadImportConfig((Dir() / "import_arrival.yaml").string()), &rep);
  EXPECT_TRUE(rep.arrival_used);
  EXPECT_TRUE(rep.arrival_crlf_added);
  EXPECT_NEAR(rep.arrival_median_s, 0.150, 1e-9);
  EXPECT_NEAR(rep.arrival_max_s, 0.150, 1e-9);
  // The repeated row's tag comes 8 ms after its predecessor's: the kept rows all read 150 ms.
  EXPECT_EQ(rep.epoch_gpst,
            GpstFromCalendar(2025, 7, 8, 19, 34, 21.854) + 150'000'000 - 125'000'000);
}

TEST(Import, QualitySigmasVelocityLatencyAndPlatform) {
  WriteLog();
  // Keep the Q5 epoch: its sigmas scaled by 5 (0.1, 0.15, 0.25 m), the fixed ones raised to a
  // floor of 0.025 m where smaller (north and east; down stays 0.05).
  std::string cfg = Config();
  const std::string gnss_line = "gnss: {file: sol.pos, quality: [1]}\n";
  cfg.replace(cfg.find(gnss_line), gnss_line.size(),
              "gnss:\n  file: sol.pos\n  quality: [1, 5]\n  velocity_latency_s: 0.1\n"
              "  sigma_by_quality:\n    1: {floor_pos_m: 0.025}\n    5: {scale: 5}\n");
  Write("import.yaml", "platform: land\n" + cfg);
  const ImportConfig c = ReadImportConfig((Dir() / "import.yaml").string());
  ImportReport rep;
  const Dataset d = ImportLog(c, &rep);
  EXPECT_EQ(d.info.platform, Platform::kLand);
  EXPECT_FALSE(rep.velocity_latency_auto);
  EXPECT_DOUBLE_EQ(d.info.gnss.VelocityLatency(), 0.1);
  // The epochs kept: 19 fixed ones and the single one (the file's 6th, 19:34:22.749).
  ASSERT_EQ(d.gnss.size(), 20u);
  int singles = 0;
  for (const GnssFix& f : d.gnss) {
    if (f.t == 1'020'000'000) {  // 22.749 - 21.729
      ++singles;
      EXPECT_NEAR((f.sigma_pos - Eigen::Vector3d(0.1, 0.15, 0.25)).norm(), 0.0, 1e-12);
    } else {
      EXPECT_NEAR((f.sigma_pos - Eigen::Vector3d(0.025, 0.03, 0.05)).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(singles, 1);
  // Written and read back, the data set keeps both.
  const fs::path out = Dir() / "dataset_q";
  fs::remove_all(out);
  WriteDataset(d, out.string());
  const Dataset back = ReadDataset(out.string());
  EXPECT_EQ(back.info.platform, Platform::kLand);
  EXPECT_DOUBLE_EQ(back.info.gnss.VelocityLatency(), 0.1);
  EXPECT_DOUBLE_EQ(back.info.gnss.latency, 0.0);

  // Refusals name the line.
  Write("bad.yaml", "platform: boat\n" + Config());
  EXPECT_THROW(ReadImportConfig((Dir() / "bad.yaml").string()), DataError);
  std::string bad = cfg;
  bad.replace(bad.find("5: {scale: 5}"), 13, "7: {scale: 5}");
  Write("bad.yaml", bad);
  try {
    ReadImportConfig((Dir() / "bad.yaml").string());
    ADD_FAILURE() << "a quality flag 7 was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sigma_by_quality"), std::string::npos) << e.what();
  }
  bad = cfg;
  bad.replace(bad.find("5: {scale: 5}"), 13, "5: {scale: 0}");
  Write("bad.yaml", bad);
  EXPECT_THROW(ReadImportConfig((Dir() / "bad.yaml").string()), DataError);
  bad = cfg;
  bad.replace(bad.find("velocity_latency_s: 0.1"), 23, "velocity_latency_s: soon");
  Write("bad.yaml", bad);
  EXPECT_THROW(ReadImportConfig((Dir() / "bad.yaml").string()), DataError);
}

TEST(Import, RegularStampsTakeTheReadJitterOut) {
  // A logger that reads a 100 Hz IMU late by 0-3 ms (its counter in whole ms): the stamps
  // jitter about the IMU's own clock. With imu.stamps: regular every row lands within 0.7 ms of
  // that clock (the local line through 51 rows averages the jitter out), against up to 3 ms as
  // logged; the rows' values are untouched.
  WriteLog();
  std::ifstream in(Dir() / "imu.csv");
  std::string line, csv;
  int k = 0;
  std::vector<double> clock;  // the IMU's sample times (ms), row by row as kept
  while (std::getline(in, line)) {
    const std::size_t comma = line.rfind(',');
    const int ms = std::stoi(line.substr(comma + 1));
    if (k > 0 && ms - 5000 == 10 * (k - 1) + 8) {  // the repeated row: keep it as it is
      csv += line + "\n";
      continue;
    }
    const double late = (k * 7919) % 4;  // 0..3 ms, scrambled
    csv +=
        line.substr(0, comma + 1) + std::to_string(5000 + 10 * k + static_cast<int>(late)) + "\n";
    clock.push_back(5000.0 + 10.0 * k);
    ++k;
  }
  Write("imu.csv", csv);
  Write("import.yaml", Config("  stamps: regular\n"));
  ImportReport rep;
  const Dataset d = ImportLog(ReadImportConfig((Dir() / "import.yaml").string()), &rep);
  ASSERT_TRUE(rep.regular_used);
  EXPECT_GT(rep.regular_max_s, 1.4e-3);
  ASSERT_EQ(d.imu.size() + 1, clock.size());
  // Relative to the first row (t = 0) and to the mean latency (1.5 ms), which the lines keep.
  double worst = 0.0;
  for (std::size_t i = 0; i < d.imu.size(); ++i) {
    const double ideal = (clock[i + 1] - clock[0]) * 1e-3;
    worst = std::max(worst, std::abs(NsToSeconds(d.imu[i].t) - ideal));
  }
  EXPECT_LT(worst, 0.7e-3);
  for (std::size_t i = 0; i < d.imu.size(); ++i)
    EXPECT_NEAR((d.imu[i].w_b - W_b(static_cast<int>(i) + 1)).norm(), 0.0, 1e-15);
  // Refused: an unknown stamps value, with its line.
  Write("bad.yaml", Config("  stamps: smooth\n"));
  EXPECT_THROW(ReadImportConfig((Dir() / "bad.yaml").string()), DataError);
}

TEST(Import, ConfigErrorsNameTheLine) {
  WriteLog();
  auto error = [](const std::string& text) {
    Write("bad.yaml", text);
    try {
      (void)ReadImportConfig((Dir() / "bad.yaml").string());
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = error(Config("  colour: red\n"));
  EXPECT_NE(e.find("bad.yaml:7: imu: unknown key 'colour'"), std::string::npos) << e;
  std::string no_start = Config();
  const std::size_t at = no_start.find("  start_gpst");
  no_start.erase(at, no_start.find('\n', at) + 1 - at);
  e = error(no_start);
  EXPECT_NE(e.find("a tag file (imu.tag) or imu.start_gpst is required"), std::string::npos) << e;
  std::string bad_time = Config();
  bad_time.replace(bad_time.find("19:34:21.854"), 12, "19:34");
  e = error(bad_time);
  EXPECT_NE(e.find("bad.yaml:5: imu.start_gpst: expected"), std::string::npos) << e;
  // Found by import_fuzz: a year far beyond 2179 overflowed int64 ns (UBSan).
  std::string far = Config();
  far.replace(far.find("2025-07-08"), 4, "9999");
  e = error(far);
  EXPECT_NE(e.find("bad.yaml:5: imu.start_gpst: expected"), std::string::npos) << e;
}

// The shared drive log (not ours; ../shared/data/rtklibexplorer_drive/), with the config we ship.
TEST(Import, SharedDriveLogIfPresent) {
  const fs::path dir =
      fs::path(SEANAV_SOURCE_DIR) / ".." / "shared" / "data" / "rtklibexplorer_drive";
  if (!fs::exists(dir / "imu_1934.csv"))
    GTEST_SKIP() << "the shared drive log is not at " << dir << " (it is not part of seanav)";
  const ImportConfig c = ReadImportConfig(
      (fs::path(SEANAV_SOURCE_DIR) / "data/logs/rtklibexplorer_drive/import.yaml").string());
  ImportReport rep;
  const Dataset d = ImportLog(c, &rep);
  // Rows timed by the IMU's counter from the tag's start (19:34:21.854), less the README's
  // 0.125 s (that offset is for tick times), and put on the local lines of the IMU's own
  // clock: the logger's read jitter is 3 ms RMS (an independent Python fit of +-25 rows gave
  // 3.01 ms, at most 10.5 ms), and the first row moves by 4 ms.
  EXPECT_FALSE(rep.arrival_used);
  ASSERT_TRUE(rep.regular_used);
  EXPECT_NEAR(rep.regular_rms_s, 3.0e-3, 0.2e-3);
  EXPECT_NEAR(rep.regular_max_s, 10.5e-3, 0.5e-3);
  EXPECT_EQ(FormatGpst(rep.epoch_gpst).substr(0, 23), "2025-07-08 19:34:21.725");
  // The .pos's velocities lag its positions by about half its 0.25 s interval (an independent
  // Python fit of position differences against integrated velocities gave 0.125 s).
  EXPECT_TRUE(rep.velocity_latency_auto);
  ASSERT_TRUE(rep.velocity_latency.found) << rep.velocity_latency.Describe();
  EXPECT_NEAR(rep.velocity_latency.latency_s, 0.125, 0.01) << rep.velocity_latency.Describe();
  EXPECT_LT(rep.velocity_latency.rms_at_estimate_m, 0.5 * rep.velocity_latency.rms_at_zero_m);
  EXPECT_DOUBLE_EQ(d.info.gnss.VelocityLatency(), rep.velocity_latency.latency_s);
  EXPECT_EQ(d.info.platform, Platform::kLand);
  EXPECT_EQ(rep.imu.repeated, 1138u);
  EXPECT_EQ(rep.gnss_read, 2197u);
  // The README's mounting makes the car level at rest (a parked car: within 3 deg) and the
  // specific force's norm near gravity (a consumer accelerometer: within 2%).
  const so3::EulerZYX<double> e = so3::EulerFromMatrix(d.info.initial.q_nb.toRotationMatrix());
  EXPECT_LT(std::abs(e.roll), 3 * kDeg);
  EXPECT_LT(std::abs(e.pitch), 3 * kDeg);
  EXPECT_NEAR(rep.level_f_b.norm(), rep.level_gravity_m_s2, 0.02 * rep.level_gravity_m_s2);
  EXPECT_NEAR(NsToSeconds(d.imu.back().t), 548.6, 0.2);
}

}  // namespace
}  // namespace seanav::logs
