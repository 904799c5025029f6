// A suite's real logs (seanav/bench/real_logs.h) on a log written here: a vehicle parked for
// two minutes, its IMU reading exactly the Earth's rate and normal gravity, its solution file
// the parked position at 4 Hz (fixed, with float epochs inside one outage). The truth is known
// without any estimator: the position never changes. The schedule's windows, what is scored
// and what is not, the errors against that truth, the report's tables and the skip of an
// absent log are checked.
#include "seanav/bench/real_logs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "seanav/bench/results.h"
#include "seanav/core/earth.h"

namespace seanav::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = M_PI / 180.0;
constexpr double kLat = 40.0966268, kLon = -105.1474483, kH = 1601.474;

fs::path Dir() {
  const fs::path d =
      fs::temp_directory_path() / ("seanav_real_logs_test_" + std::to_string(::getpid()));
  fs::create_directories(d / "log");
  return d;
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// 120 s at 100 Hz from GPST 2025-07-08 19:34:20.000; fixes at 4 Hz from 19:34:20.250 to
// 19:36:19.750, quality 2 (float) from 50.25 to 52.25 s after the first.
void WriteLog() {
  const fs::path d = Dir();
  Write(d / "map.yaml",
        "fields: 7\ntime: {column: 7, unit: ms}\naccel: {columns: [1, 2, 3], unit: m/s^2}\n"
        "gyro: {columns: [4, 5, 6], unit: rad/s}\n");
  // Level, heading north: the body is the NED frame; the IMU reads -g and the Earth's rate.
  const Eigen::Vector3d g = earth::NormalGravityNed(kLat * kDeg, kH);
  const Eigen::Vector3d w = earth::EarthRateNed(kLat * kDeg);
  std::string csv;
  char line[256];
  for (int i = 0; i <= 12000; ++i) {
    // Alternate the last digit so no row repeats the one before (a repeat is dropped).
    const double tweak = (i % 2) * 1e-12;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", -g.x(), -g.y(),
                  -g.z() + tweak, w.x(), w.y(), w.z(), 10 * i);
    csv += line;
  }
  Write(d / "log" / "imu.csv", csv);
  std::string pos =
      "% program   : RTKLIB ver.demo5\n"
      "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   "
      "sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  for (int k = 1; k < 480; ++k) {
    const double s = 20.0 + 0.25 * k;  // s of the minute 19:34, past 60 into 19:35, 19:36
    const int minute = 34 + static_cast<int>(s / 60.0);
    const double after_first = 0.25 * (k - 1);
    const int q = after_first >= 50.25 && after_first < 52.5 ? 2 : 1;
    std::snprintf(line, sizeof line,
                  "2025/07/08 19:%02d:%06.3f   %.7f %.7f  %.4f   %d  21   0.0100   0.0100   "
                  "0.0200   0.0000   0.0000   0.0000   0.00    0.0\n",
                  minute, std::fmod(s, 60.0), kLat, kLon, kH, q);
    pos += line;
  }
  Write(d / "log" / "sol.pos", pos);
  Write(d / "import.yaml",
        "name: parked\nplatform: land\nlog_dir: log\n"
        "imu:\n  file: imu.csv\n  mapping: map.yaml\n"
        "  start_gpst: \"2025-07-08 19:34:20.000\"\n"
        "  noise: {gyro_noise_rad_s_sqrt_hz: 1e-4, accel_noise_m_s2_sqrt_hz: 1e-3,\n"
        "          gyro_bias_rw_rad_s2_sqrt_hz: 1e-6, accel_bias_rw_m_s3_sqrt_hz: 1e-4,\n"
        "          gyro_bias_sigma_rad_s: 1e-3, accel_bias_sigma_m_s2: 0.05}\n"
        "gnss: {file: sol.pos, quality: [1, 2]}\n"
        "initial: {yaw_deg: 0, level_s: 1}\n");
}

std::string SuiteFile(const std::string& extra = "") {
  const fs::path p = Dir() / "suite.yaml";
  Write(p,
        "name: parked_log\nestimators: [eskf, rts]\nlogs:\n"
        "  - config: import.yaml\n"
        "    outages: {start_s: 20, length_s: 10, spacing_s: 30, end_margin_s: 10}\n"
        "    yaw_reference: {label: rts, from_s: 10, within_deg: 2}\n" +
            extra);
  return p.string();
}

TEST(RealLogs, ParkedLogOnItsScheduleAgainstTheKnownPosition) {
  WriteLog();
  const Suite s = LoadSuite(SuiteFile(), {});
  ASSERT_EQ(s.logs.size(), 1u);
  EXPECT_TRUE(s.blocks.empty());
  EXPECT_EQ(s.logs[0].name, "parked");
  EXPECT_EQ(s.logs[0].score_quality, std::vector<int>{1});  // the default: RTK-fixed only
  const fs::path out = Dir() / "out";
  fs::remove_all(out);
  const json r = RunLog(s, 0, out.string());
  ASSERT_TRUE(r["skipped"].is_null()) << r["skipped"];
  EXPECT_EQ(r["key"], "log/parked");
  // The first fix at 0.25 s, the last at 119.75 s on the data set's base (t = 0 at 20.000).
  EXPECT_NEAR(r["dataset"]["gnss_first_s"].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(r["dataset"]["gnss_last_s"].get<double>(), 119.75, 1e-9);
  // Windows from 20.25 s every 30 s while they end by 109.75 s: 20.25, 50.25, 80.25.
  EXPECT_EQ(r["schedule"]["drop_gnss"], "20.250:10.000,50.250:10.000,80.250:10.000");
  EXPECT_EQ(r["schedule"]["withheld"].get<std::size_t>(), 120u);  // 40 fixes each
  ASSERT_EQ(r["estimators"].size(), 2u);
  for (const json& e : r["estimators"]) {
    ASSERT_EQ(e["outages"].size(), 3u);
    // The float epochs (50.25 .. 52.25 s after the first fix: 9) are withheld, not scored.
    EXPECT_EQ(e["outages"][0]["fixes"].get<std::size_t>(), 40u);
    EXPECT_EQ(e["outages"][1]["fixes"].get<std::size_t>(), 31u);
    EXPECT_EQ(e["outages"][1]["unscored"].get<std::size_t>(), 9u);
    // Parked: the position never moved, and the IMU says so exactly; the estimate stays within
    // centimetres of it (noise-free data, the fixes' 1 cm sigmas).
    for (const json& o : e["outages"]) {
      EXPECT_EQ(o["missing"].get<std::size_t>(), 0u);
      EXPECT_LT(o["max_h_m"].get<double>(), 0.02) << e["label"];
    }
    const auto [median, worst] = MedianAndWorst({e["outages"][0]["max_h_m"].get<double>(),
                                                 e["outages"][1]["max_h_m"].get<double>(),
                                                 e["outages"][2]["max_h_m"].get<double>()});
    EXPECT_DOUBLE_EQ(e["median_max_h_m"].get<double>(), median);
    EXPECT_DOUBLE_EQ(e["worst_max_h_m"].get<double>(), worst);
    // With every fix: the consistency figures per kind.
    bool position = false;
    for (const json& k : e["full"]["nis"]) position = position || k["kind"] == "gnss_position";
    EXPECT_TRUE(position) << e["label"];
  }
  // The filter's yaw against the smoother's, parked with the heading held.
  const json& f = r["estimators"][0]["full"];
  ASSERT_TRUE(f["yaw_within"].is_number());
  EXPECT_GT(f["yaw_compared"].get<std::size_t>(), 100u);
  EXPECT_TRUE(r["estimators"][1]["full"]["yaw_within"].is_null());  // the reference itself
  EXPECT_TRUE(fs::is_regular_file(out / "runs" / "log" / "parked" / "outages.csv"));
  EXPECT_TRUE(fs::is_regular_file(out / "runs" / "log" / "parked" / "yaw.csv"));

  // The tables name the log, its schedule and every estimator.
  json results;
  results["suite"] = {{"name", s.name}, {"description", ""}, {"file", s.file}, {"text", s.text}};
  results["versions"] = {{"seanav", "test"}, {"simulator", "test"}};
  results["runs"] = json::array();
  results["logs"] = json::array({r});
  Aggregate(&results);
  const std::string text = FormatTables(results);
  EXPECT_NE(text.find("real log parked: 120 s"), std::string::npos) << text;
  EXPECT_NE(text.find("3 outages of 10 s every 30 s"), std::string::npos) << text;
  const std::string md = FormatReport(results, {});
  EXPECT_NE(md.find("## Real log parked"), std::string::npos) << md;
  EXPECT_NE(md.find("| rts |"), std::string::npos) << md;
}

TEST(RealLogs, AbsentLogIsSkippedSayingWhatIsMissing) {
  WriteLog();
  const fs::path empty = Dir() / "empty";
  fs::create_directories(empty);
  const Suite s = LoadSuite(SuiteFile("    log_dir: empty\n"), {});
  const json r = RunLog(s, 0, "");
  ASSERT_TRUE(r["skipped"].is_string());
  EXPECT_NE(r["skipped"].get<std::string>().find("imu.csv"), std::string::npos) << r["skipped"];
  EXPECT_TRUE(r["estimators"].empty());
}

TEST(RealLogs, SuiteErrorsNameTheLine) {
  WriteLog();
  auto fails = [](const std::string& body, const std::string& what) {
    const fs::path p = Dir() / "bad.yaml";
    Write(p, body);
    try {
      (void)LoadSuite(p.string(), {});
      ADD_FAILURE() << "accepted: " << body;
    } catch (const SuiteError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string head = "name: x\nestimators: [eskf]\nlogs:\n  - config: import.yaml\n";
  fails(head, "bad.yaml:4: logs[0]: missing 'outages'");
  fails(head + "    outages: {start_s: 5, length_s: 10, spacing_s: 5}\n",
        "bad.yaml:5: logs[0].outages: outage schedule: spacing_s");
  fails(head + "    outages: {length_s: 10}\n    yaw_reference: {label: batch}\n",
        "bad.yaml:6: logs[0].yaw_reference: no estimator labelled 'batch'");
  fails("name: x\nestimators: [eskf]\nlogs:\n  - config: nowhere\n    outages: {}\n",
        "bad.yaml:4: logs[0].config: no import config 'nowhere'");
  fails(head + "    outages: {}\n    score_quality: [1.5]\n",
        "bad.yaml:6: logs[0].score_quality: expected integer flags");
}

}  // namespace
}  // namespace seanav::bench
