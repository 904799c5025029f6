// The KF-GINS / OB_GINS text readers on small files written here: increments of a known
// constant rotation and specific force give exactly those rates (with jitter, gaps, an
// odometer column), the GNSS sigmas and velocity, the .nav attitude against Eigen's own
// ZYX rotations and the physical meaning of roll, pitch and yaw, the conversion to a data set
// (start, end, truth, antenna, initial estimate, noise units) read back by the strict data set
// reader, and every refusal with its line and column.
#include "seanav/logs/kfgins.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "seanav/core/csv.h"
#include "seanav/core/dataset.h"
#include "seanav/core/earth.h"

namespace seanav::logs {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = earth::kDegToRad;

// A file named after the running test, so tests run in parallel do not share one.
std::string Write(const std::string& name, const std::string& text) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_kfgins_" + test + "_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string Row(const std::vector<double>& v) {
  std::string s;
  char buf[40];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%.17g", x);
    s += (s.empty() ? "" : "  ") + std::string(buf);
  }
  return s + "\n";
}

// Time with 3 decimals as the data sets write it, then the increments.
std::string ImuRow(double sow, const Eigen::Vector3d& dth, const Eigen::Vector3d& dv) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f  ", sow);
  return buf + Row({dth(0), dth(1), dth(2), dv(0), dv(1), dv(2)});
}

const Eigen::Vector3d kW(0.1, -0.2, 0.3);   // rad/s
const Eigen::Vector3d kF(0.5, -0.3, -9.8);  // m/s^2

template <typename F>
std::string Error(F f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return std::string("invalid_argument: ") + e.what();
  }
  return "";
}

std::string ImuError(const std::string& text, const KfGinsImuOptions& o = {}) {
  return Error([&] { (void)ReadKfGinsImu(Write("bad.txt", text), 2200, o); });
}
std::string GnssError(const std::string& text) {
  return Error([&] { (void)ReadKfGinsGnss(Write("bad.txt", text), 2200); });
}
std::string NavError(const std::string& text) {
  return Error([&] { (void)ReadKfGinsNav(Write("bad.nav", text)); });
}

TEST(KfGinsImu, IncrementsOfAConstantMotionGiveItsRates) {
  // Intervals of 5 ms with one of 6 ms (jitter) and a gap of 0.5 s (lost samples: the row after
  // it still holds 5 ms of increments, as a logger that drops rows writes them).
  const std::vector<double> sow = {1000.000, 1000.005, 1000.010, 1000.016,
                                   1000.021, 1000.521, 1000.526};
  const std::vector<double> span = {0.005, 0.005, 0.005, 0.006, 0.005, 0.005, 0.005};
  std::string text;
  for (std::size_t k = 0; k < sow.size(); ++k) text += ImuRow(sow[k], kW * span[k], kF * span[k]);
  const KfGinsImuFile f = ReadKfGinsImu(Write("imu.txt", text), 2200);
  ASSERT_EQ(f.rows.size(), sow.size());
  EXPECT_FALSE(f.has_odometer);
  ASSERT_EQ(f.gap_lines, std::vector<std::size_t>{6});
  for (std::size_t k = 0; k < sow.size(); ++k) {
    const KfGinsImuRow& r = f.rows[k];
    EXPECT_EQ(r.line, k + 1);
    EXPECT_EQ(r.gpst, GpstFromWeekSeconds(2200, sow[k]));
    EXPECT_EQ(r.dt, SecondsToNs(span[k])) << "row " << k;  // first and after-gap: 1/200 s
    EXPECT_EQ(r.after_gap, k == 5);
    const double dt = NsToSeconds(r.dt);
    EXPECT_LT((r.dtheta_b / dt - kW).norm(), 1e-14) << "row " << k;
    EXPECT_LT((r.dv_b / dt - kF).norm(), 1e-13) << "row " << k;
  }
  // GPS week 2200, 1000 s: (2200 * 7 * 86400 + 1000) s after the GPS epoch.
  EXPECT_EQ(f.rows[0].gpst, (2200LL * 604800 + 1000) * kNsPerSecond);
}

TEST(KfGinsImu, ReadsTheOdometerColumnOfObGins) {
  std::string t;
  for (int k = 0; k < 3; ++k) {
    std::string row = ImuRow(5.0 + 0.005 * k, kW * 0.005, kF * 0.005);
    row.insert(row.size() - 1, "  3.25");
    t += row;
  }
  const KfGinsImuFile f = ReadKfGinsImu(Write("imu8.txt", t), 0);
  ASSERT_EQ(f.rows.size(), 3u);
  EXPECT_TRUE(f.has_odometer);
  EXPECT_EQ(f.rows[2].odometer_m_s, 3.25);
}

TEST(KfGinsImu, RepeatedRowsAreRefusedOrExactOnesDropped) {
  const std::string a = ImuRow(10.000, kW * 0.005, kF * 0.005);
  const std::string b = ImuRow(10.005, kW * 0.005, kF * 0.005);
  const std::string c = ImuRow(10.010, kW * 0.005, kF * 0.005);
  const std::string text = a + b + "\n" + b + c;  // the repeat on line 4, after a blank line
  EXPECT_EQ(ImuError(text), Write("bad.txt", "") +
                                ":4:1: the time repeats line 2's (a repeated row; "
                                "RepeatedRows::kDropExact drops exact repeats)");
  KfGinsImuOptions o;
  o.repeated = RepeatedRows::kDropExact;
  const KfGinsImuFile f = ReadKfGinsImu(Write("rep.txt", text), 0, o);
  EXPECT_EQ(f.rows.size(), 3u);
  EXPECT_EQ(f.repeated_lines, std::vector<std::size_t>{4});
  EXPECT_EQ(f.rows[2].dt, SecondsToNs(0.005));  // the next row's interval from the kept one
  // The same time with other values is refused even so.
  const std::string other = ImuRow(10.005, kW * 0.004, kF * 0.005);
  EXPECT_EQ(ImuError(a + b + other, o),
            Write("bad.txt", "") +
                ":3:1: the time repeats line 2's with other values (only exact repeats are "
                "dropped)");
}

TEST(KfGinsImu, RefusesBadRowsWithLineAndColumn) {
  const std::string a = ImuRow(10.000, kW * 0.005, kF * 0.005);
  const std::string p = Write("bad.txt", "");
  EXPECT_EQ(ImuError(a + "10.005 1 2 3 4 5\n"),
            p + ":2:16: expected 7 columns (seconds_of_week dtheta_x_rad dtheta_y_rad "
                "dtheta_z_rad dv_x_m_s dv_y_m_s dv_z_m_s) or 8 columns (seconds_of_week "
                "dtheta_x_rad dtheta_y_rad dtheta_z_rad dv_x_m_s dv_y_m_s dv_z_m_s odometer_m_s) "
                "in a KF-GINS IMU file, got 6");
  EXPECT_EQ(ImuError(a + "10.005 0 0 x 0 0 0\n"),
            p + ":2:12: dtheta_z_rad: expected a number, got 'x'");
  EXPECT_EQ(ImuError(a + "10.005 0 0 0 nan 0 0\n"),
            p + ":2:14: dv_x_m_s: expected a number, got 'nan'");
  EXPECT_EQ(ImuError(a + "10.005 0 0 0 0 inf 0\n"),
            p + ":2:16: dv_y_m_s: expected a number, got 'inf'");
  EXPECT_EQ(ImuError("604800 0 0 0 0 0 0\n"),
            p + ":1:1: seconds of week: expected a time in [0, 604800) s, got '604800'");
  EXPECT_EQ(ImuError(a + ImuRow(9.995, kW * 0.005, kF * 0.005)),
            p + ":2:1: the time goes back by 0.005 s from line 1");
  EXPECT_EQ(ImuError(ImuRow(604799.995, kW * 0.005, kF * 0.005) + a),
            p + ":2:1: the time goes back by 604789.995 s from line 1 (a GPS week rollover "
                "inside a file is not supported)");
  // Increments in degrees: a slow turn passes for a faster one, a turn of 1 rad/s does not.
  const Eigen::Vector3d fast(0.0, 0.0, 1.0);
  EXPECT_NE(ImuError(a + ImuRow(10.005, fast * 0.005 / kDeg, kF * 0.005))
                .find(p + ":2:9: angle increments of 0.286478898 rad over 0.005 s imply "
                          "57.2957795 rad/s, above 50 (degrees instead of radians?"),
            std::string::npos);
  // Specific forces written where increments belong: gravity reads as 200 g.
  EXPECT_NE(ImuError(a + ImuRow(10.005, kW * 0.005, kF)).find(p + ":2:"), std::string::npos);
  EXPECT_NE(ImuError(a + ImuRow(10.005, kW * 0.005, kF))
                .find("m/s^2, above 400 (specific "
                      "forces instead of increments?"),
            std::string::npos);
  // A time stamp a microsecond after the previous one makes the same increments absurd.
  EXPECT_NE(ImuError(a + ImuRow(10.0, kW * 0.005, kF * 0.005).replace(0, 6, "10.000001"))
                .find(":2:12: angle increments"),
            std::string::npos);
  // 7 then 8 columns.
  std::string eight = ImuRow(10.005, kW * 0.005, kF * 0.005);
  eight.insert(eight.size() - 1, " 1.5");
  EXPECT_EQ(
      ImuError(a + eight).substr(p.size()),
      ":2:" + std::to_string(eight.size() - 3) + ": the number of columns changed (7 on line 1)");
  EXPECT_EQ(Error([&] { (void)ReadKfGinsImu(Write("ok.txt", a), -1); }),
            "invalid_argument: GPS week -1: expected 0 .. 10434");
  KfGinsImuOptions o;
  o.max_interval_s = 0.004;
  EXPECT_EQ(o.Validate(), "imu.max_interval_s: expected more than one nominal interval 1/rate_hz");
  EXPECT_EQ(Error([&] { (void)ReadKfGinsImu(Write("none.txt", ""), 0); }), "");
  EXPECT_EQ(Error([&] { (void)ReadKfGinsImu("/nonexistent/imu.txt", 0); }),
            "/nonexistent/imu.txt: cannot open the KF-GINS IMU file");
}

TEST(KfGinsGnss, ReadsPositionsSigmasAndTheVelocityOfThe13ColumnFiles) {
  const KfGinsGnssFile f7 =
      ReadKfGinsGnss(Write("g7.txt",
                           "456250.000    30.4447858054   114.4718661162     21.095    0.010    "
                           "0.009    0.019 \n"
                           "456251.000    30.4447857891   114.4718661133     21.091    0.011    "
                           "0.008    0.020 \n"),
                     2000);
  ASSERT_EQ(f7.rows.size(), 2u);
  EXPECT_FALSE(f7.has_velocity);
  EXPECT_EQ(f7.rows[1].gpst, GpstFromWeekSeconds(2000, 456251.0));
  EXPECT_DOUBLE_EQ(f7.rows[0].fix.pos.lat, 30.4447858054 * kDeg);
  EXPECT_DOUBLE_EQ(f7.rows[0].fix.pos.lon, 114.4718661162 * kDeg);
  EXPECT_DOUBLE_EQ(f7.rows[0].fix.pos.h, 21.095);
  EXPECT_EQ(f7.rows[1].fix.sigma_pos, Eigen::Vector3d(0.011, 0.008, 0.020));
  EXPECT_FALSE(f7.rows[0].fix.has_velocity);
  EXPECT_EQ(f7.rows[1].line, 2u);

  const KfGinsGnssFile f13 = ReadKfGinsGnss(
      Write("g13.txt", "100.5 30 114 20 1.5 -2.5 0.25 0.01 0.02 0.03 0.1 0.2 0.3\n"), 2000);
  ASSERT_EQ(f13.rows.size(), 1u);
  EXPECT_TRUE(f13.has_velocity);
  const GnssFix& g = f13.rows[0].fix;
  EXPECT_TRUE(g.has_velocity);
  EXPECT_EQ(g.v_n, Eigen::Vector3d(1.5, -2.5, 0.25));
  EXPECT_EQ(g.sigma_pos, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(g.sigma_vel, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(KfGinsGnss, RefusesBadRowsWithLineAndColumn) {
  const std::string p = Write("bad.txt", "");
  const std::string a = "100 30 114 20 0.01 0.02 0.03\n";
  EXPECT_EQ(GnssError(a + "101 30 114 20 0.01 0.02\n"),
            p + ":2:20: expected 7 columns (seconds_of_week lat_deg lon_deg h_m sigma_n_m "
                "sigma_e_m sigma_d_m) or 13 columns (seconds_of_week lat_deg lon_deg h_m vn_m_s "
                "ve_m_s vd_m_s sigma_n_m sigma_e_m sigma_d_m sigma_vn_m_s sigma_ve_m_s "
                "sigma_vd_m_s) in a KF-GINS GNSS file, got 6");
  EXPECT_EQ(GnssError(a + "101 91 114 20 0.01 0.02 0.03\n"),
            p + ":2:5: latitude: expected degrees in [-90, 90]");
  EXPECT_EQ(GnssError(a + "101 30 181 20 0.01 0.02 0.03\n"),
            p + ":2:8: longitude: expected degrees in [-180, 180]");
  EXPECT_EQ(GnssError(a + "101 30 114 20 0.01 0 0.03\n"),
            p + ":2:20: position sigma: expected > 0");
  EXPECT_EQ(GnssError(a + "101 30 114 20 1 2 3 0.01 0.02 0.03 0.1 -0.2 0.3\n"),
            p + ":2:45: the number of columns changed (7 on line 1)");
  EXPECT_EQ(GnssError("101 30 114 20 1 2 3 0.01 0.02 0.03 0.1 -0.2 0.3\n"),
            p + ":1:40: velocity sigma: expected > 0");
  EXPECT_EQ(GnssError(a + a), p + ":2:1: the time repeats line 1's (a repeated row; "
                                  "RepeatedRows::kDropExact drops exact repeats)");
  EXPECT_EQ(GnssError(a + "99 30 114 20 0.01 0.02 0.03\n"),
            p + ":2:1: the time goes back by 1 s from line 1");
  EXPECT_EQ(GnssError(a + "101 30 114 2O 0.01 0.02 0.03\n"),
            p + ":2:12: h_m: expected a number, got '2O'");
  const KfGinsGnssFile f = ReadKfGinsGnss(
      Write("rep.txt", a + a + "101 30 114 20 0.01 0.02 0.03\n"), 0, RepeatedRows::kDropExact);
  EXPECT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.repeated_lines, std::vector<std::size_t>{2});
}

// The .nav's roll, pitch, yaw (deg) against Eigen's own rotations, R = Rz(yaw) Ry(pitch)
// Rx(roll), and against what the angles mean for a vessel in NED.
TEST(KfGinsNav, AttitudeIsZyxWithYawFromNorth) {
  const double roll = 5.0, pitch = -10.0, yaw = 250.0;
  const KfGinsNavFile f = ReadKfGinsNav(
      Write("t.nav", Row({2200, 1000.5, 30.5, 114.25, 21.5, 1.0, -2.0, 0.5, roll, pitch, yaw}) +
                         Row({2200, 1000.6, 30.5, 114.25, 21.5, 0, 0, 0, 0, 30, 0}) +
                         Row({2200, 1000.7, 30.5, 114.25, 21.5, 0, 0, 0, 0, 0, 90}) +
                         Row({2200, 1000.8, 30.5, 114.25, 21.5, 0, 0, 0, 30, 0, 0})));
  ASSERT_EQ(f.rows.size(), 4u);
  const KfGinsNavRow& r = f.rows[0];
  EXPECT_EQ(r.week, 2200);
  EXPECT_EQ(r.gpst, GpstFromWeekSeconds(2200, 1000.5));
  EXPECT_DOUBLE_EQ(r.pos.lat, 30.5 * kDeg);
  EXPECT_DOUBLE_EQ(r.pos.lon, 114.25 * kDeg);
  EXPECT_EQ(r.pos.h, 21.5);
  EXPECT_EQ(r.v_n, Eigen::Vector3d(1.0, -2.0, 0.5));
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((r.q_nb.toRotationMatrix() - R).norm(), 1e-14);
  EXPECT_GE(r.q_nb.w(), 0.0);
  // Pitch 30: the bow (body x) points up, i.e. -down. Yaw 90: the bow points east. Roll 30:
  // the starboard side (body y) goes down.
  const Eigen::Vector3d bow = f.rows[1].q_nb * Eigen::Vector3d::UnitX();
  EXPECT_LT((bow - Eigen::Vector3d(std::cos(30 * kDeg), 0, -0.5)).norm(), 1e-15);
  EXPECT_LT((f.rows[2].q_nb * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  const Eigen::Vector3d starboard = f.rows[3].q_nb * Eigen::Vector3d::UnitY();
  EXPECT_LT((starboard - Eigen::Vector3d(0, std::cos(30 * kDeg), 0.5)).norm(), 1e-15);
}

TEST(KfGinsNav, RefusesBadRowsWithLineAndColumn) {
  const std::string p = Write("bad.nav", "");
  const std::string a = "2200 1000.5 30.5 114.25 21.5 1 -2 0.5 5 -10 250\n";
  EXPECT_EQ(NavError(a + "2200 1000.6 30.5 114.25 21.5 1 -2 0.5 5 -10\n"),
            p + ":2:41: expected 11 columns (gps_week seconds_of_week lat_deg lon_deg h_m vn_m_s "
                "ve_m_s vd_m_s roll_deg pitch_deg yaw_deg) in a KF-GINS .nav file, got 10");
  EXPECT_EQ(NavError(a + "2200.5 1000.6 30.5 114.25 21.5 1 -2 0.5 5 -10 250\n"),
            p + ":2:1: gps_week: expected a whole number, got '2200.5'");
  // Found by kfgins_fuzz: a week this large overflowed int64 ns (UBSan).
  EXPECT_EQ(NavError(a + "165495918 1000.6 30.5 114.25 21.5 1 -2 0.5 5 -10 250\n"),
            p + ":2:1: gps_week: expected 0 .. 10434");
  EXPECT_EQ(NavError(a + "2200 1000.6 30.5 114.25 21.5 1 -2 0.5 181 -10 250\n"),
            p + ":2:39: roll: expected degrees in [-180, 180]");
  EXPECT_EQ(NavError(a + "2200 1000.6 30.5 114.25 21.5 1 -2 0.5 5 -91 250\n"),
            p + ":2:41: pitch: expected degrees in [-90, 90]");
  EXPECT_EQ(NavError(a + "2200 1000.6 30.5 114.25 21.5 1 -2 0.5 5 -10 361\n"),
            p + ":2:45: yaw: expected degrees in [-360, 360]");
  EXPECT_EQ(NavError(a + "2200 1000.4 30.5 114.25 21.5 1 -2 0.5 5 -10 250\n"),
            p + ":2:6: the time goes back by 0.1 s from line 1");
  // A new week starts the seconds of week again: not a step back.
  EXPECT_EQ(NavError(a + "2201 0.5 30.5 114.25 21.5 1 -2 0.5 5 -10 250\n"), "");
}

// A small data set: IMU at 200 Hz from 1000 s of week 2200, GNSS at 2 Hz, truth at 10 Hz off
// the IMU's times, a start between two IMU rows and an end before the last.
struct Sample {
  KfGinsFiles files;
  KfGinsOptions options;
};

Sample MakeSample() {
  Sample s;
  std::string imu;
  for (int k = 0; k <= 400; ++k) {
    imu += ImuRow(1000.0 + 0.005 * k, kW * 0.005, kF * 0.005);
    if (k == 200) imu += ImuRow(1000.0 + 0.005 * k, kW * 0.005, kF * 0.005);  // line 202
  }
  std::string gnss;
  for (int k = 0; k <= 4; ++k)
    gnss += Row({1000.0 + 0.5 * k, 30.5, 114.25 + 1e-5 * k, 21.0, 0.01, 0.02 + 0.01 * k, 0.03});
  std::string nav;
  for (int k = 0; k <= 20; ++k)
    nav += Row({2200, 1000.05 + 0.1 * k, 30.5 + 1e-6 * k, 114.25, 21.0 + 0.1 * k, 1.0 + 0.1 * k,
                -2.0, 0.5, 0.0, 0.0, 10.0 + 2.0 * k});
  s.files = {Write("imu.txt", imu), Write("gnss.txt", gnss), Write("truth.nav", nav)};
  KfGinsOptions& o = s.options;
  o.start_sow_s = 1000.5025;  // t = 0 at the IMU row of 1000.500
  o.end_sow_s = 1001.8;
  o.imu.repeated = RepeatedRows::kDropExact;
  o.lever_arm_b_m = Eigen::Vector3d(1.0, 0.5, -2.0);
  o.arw_deg_sqrt_h = 0.1;
  o.vrw_m_s_sqrt_h = 0.2;
  o.gyro_bias_std_deg_h = 25.0;
  o.accel_bias_std_mgal = 200.0;
  o.bias_corr_time_h = 1.0;
  o.gyro_scale_std_ppm = 300.0;
  return s;
}

TEST(KfGinsToDataset, MakesADataSetTheStrictReaderAccepts) {
  const Sample s = MakeSample();
  KfGinsReport rep;
  const Dataset d = KfGinsToDataset(s.files, s.options, &rep);
  EXPECT_EQ(rep.gps_week, 2200);  // from the .nav
  EXPECT_EQ(rep.gpst_start, GpstFromWeekSeconds(2200, 1000.5));
  EXPECT_EQ(rep.imu_rows_read, 401u);
  EXPECT_EQ(rep.imu_before_start, 101u);  // 1000.000 ... 1000.500
  EXPECT_EQ(rep.imu_after_end, 40u);      // 1001.805 ... 1002.000
  EXPECT_EQ(rep.imu_repeated_lines, std::vector<std::size_t>{202});
  ASSERT_EQ(d.imu.size(), 260u);
  EXPECT_EQ(d.imu.front().t, SecondsToNs(0.005));
  EXPECT_EQ(d.imu.back().t, SecondsToNs(1.3));
  for (const ImuSample& x : d.imu) {
    EXPECT_LT((x.w_b - kW).norm(), 1e-14);
    EXPECT_LT((x.f_b - kF).norm(), 1e-13);
  }
  // GNSS: 1000.0 and 1000.5 (t = 0) before, 1002.0 after; 1001.0 and 1001.5 kept.
  EXPECT_EQ(rep.gnss_outside, 3u);
  ASSERT_EQ(d.gnss.size(), 2u);
  EXPECT_EQ(d.gnss[0].t, SecondsToNs(0.5));
  EXPECT_LT((d.gnss[1].sigma_pos - Eigen::Vector3d(0.01, 0.05, 0.03)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(d.info.gnss.rate_hz, 2.0);
  EXPECT_EQ(d.info.gnss.lever_arm_b, s.options.lever_arm_b_m);
  EXPECT_FALSE(d.info.gnss.velocity);
  // Truth rows 1000.55 ... 1001.75 inside [0, 1.3 s].
  EXPECT_EQ(rep.truth_outside, 8u);
  ASSERT_EQ(d.truth.size(), 13u);
  EXPECT_EQ(d.truth[0].t, SecondsToNs(0.05));
  EXPECT_NEAR(d.info.truth_rate_hz, 10.0, 1e-6);
  for (const TruthRecord& x : d.truth) {
    // The antenna sits at the lever arm, turned into NED by the attitude.
    const Eigen::Vector3d l_n = x.q_nb * s.options.lever_arm_b_m;
    EXPECT_LT((earth::NedDifference(x.antenna, x.pos) - l_n).norm(), 1e-6);
    EXPECT_EQ(x.b_g, Eigen::Vector3d::Zero());
  }
  // The initial estimate halfway between the truth rows of 1000.45 and 1000.55.
  const InitialEstimate& e = d.info.initial;
  EXPECT_TRUE(rep.initial_from_truth);
  EXPECT_EQ(e.t, 0);
  EXPECT_NEAR(e.pos.lat, (30.5 + 4.5e-6) * kDeg, 1e-15);
  EXPECT_NEAR(e.pos.h, 21.45, 1e-12);
  EXPECT_LT((e.v_n - Eigen::Vector3d(1.45, -2.0, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(so3::EulerFromQuat(e.q_nb).yaw, 19.0 * kDeg, 1e-12);
  // Noise: an ARW of 0.1 deg/sqrt(h) spreads the angle by 0.1 deg in one hour; a Gauss-Markov
  // bias's random-walk density q and time tau keep its variance at q tau / 2 = sigma^2.
  const ImuNoiseParams& n = d.info.imu_noise;
  EXPECT_NEAR(n.gyro_noise * std::sqrt(3600.0), 0.1 * kDeg, 1e-15);
  EXPECT_NEAR(n.accel_noise * std::sqrt(3600.0), 0.2, 1e-15);
  EXPECT_NEAR(n.gyro_bias_sigma * 3600.0, 25.0 * kDeg, 1e-15);
  EXPECT_NEAR(n.accel_bias_sigma, 200.0 * 1e-3 * 1e-2, 1e-15);  // mGal = 1e-3 cm/s^2
  EXPECT_NEAR(n.gyro_bias_rw * n.gyro_bias_rw * 3600.0 / 2.0, n.gyro_bias_sigma * n.gyro_bias_sigma,
              1e-20);
  EXPECT_NEAR(n.accel_bias_rw * n.accel_bias_rw * 3600.0 / 2.0,
              n.accel_bias_sigma * n.accel_bias_sigma, 1e-20);
  EXPECT_EQ(e.sigma_b_g, Eigen::Vector3d::Constant(n.gyro_bias_sigma));
  EXPECT_DOUBLE_EQ(d.info.imu_unmodelled.gyro_scale, 3e-4);
  EXPECT_EQ(d.info.model, "real");
  EXPECT_FALSE(d.info.earth.flat_earth);
  EXPECT_NE(d.info.description.find("t = 0 is GPST week 2200, 1000.5 s of week"),
            std::string::npos);

  // The strict reader takes it back unchanged.
  const fs::path dir =
      fs::temp_directory_path() / ("seanav_kfgins_dataset_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WriteDataset(d, dir.string());
  const Dataset back = ReadDataset(dir.string());
  ASSERT_EQ(back.imu.size(), d.imu.size());
  EXPECT_EQ(back.imu[7].w_b, d.imu[7].w_b);
  ASSERT_EQ(back.gnss.size(), d.gnss.size());
  ASSERT_EQ(back.truth.size(), d.truth.size());
  EXPECT_EQ(back.info.initial.t, 0);

  const std::vector<std::string> lines = rep.Lines();
  EXPECT_EQ(lines[0], "t = 0 is GPST week 2200, 1000.5 s of week (" +
                          std::to_string(GpstFromWeekSeconds(2200, 1000.5)) +
                          " ns since the GPS epoch)");
  EXPECT_EQ(lines[1], "IMU: 401 rows read, 101 at or before t = 0 and 40 after the end left out");
  EXPECT_EQ(lines[2], "IMU: 1 repeated rows dropped (lines 202)");
}

TEST(KfGinsToDataset, TakesTheGivenInitialStateAndWeekWithoutTruth) {
  Sample s = MakeSample();
  s.files.nav.clear();
  EXPECT_EQ(Error([&] { (void)KfGinsToDataset(s.files, s.options); }),
            "invalid_argument: gps_week: -1 takes the week from the .nav's first row, but there "
            "is no .nav; give the week of the IMU and GNSS files' seconds of week");
  s.options.gps_week = 2200;
  s.options.initial_pos_deg_deg_m = Eigen::Vector3d(30.5, 114.25, 21.0);
  s.options.initial_vel_n_m_s = Eigen::Vector3d(1, 2, 3);
  s.options.initial_rpy_deg = Eigen::Vector3d(1, 2, 30);
  s.options.initial_gyro_bias_deg_h = Eigen::Vector3d(36, 0, 0);
  KfGinsReport rep;
  const Dataset d = KfGinsToDataset(s.files, s.options, &rep);
  EXPECT_FALSE(rep.initial_from_truth);
  EXPECT_TRUE(d.truth.empty());
  const InitialEstimate& e = d.info.initial;
  EXPECT_DOUBLE_EQ(e.pos.lat, 30.5 * kDeg);
  EXPECT_EQ(e.v_n, Eigen::Vector3d(1, 2, 3));
  const so3::EulerZYX<double> a = so3::EulerFromQuat(e.q_nb);
  EXPECT_NEAR(a.roll, 1 * kDeg, 1e-14);
  EXPECT_NEAR(a.pitch, 2 * kDeg, 1e-14);
  EXPECT_NEAR(a.yaw, 30 * kDeg, 1e-14);
  EXPECT_NEAR(e.b_g(0) * 3600.0, 36.0 * kDeg, 1e-15);  // 36 deg/h = 0.01 deg/s
}

TEST(KfGinsToDataset, RefusesBadOptionsAndDisjointFiles) {
  Sample s = MakeSample();
  KfGinsOptions o = s.options;
  o.arw_deg_sqrt_h = 0.0;
  EXPECT_EQ(o.Validate(), "arw_deg_sqrt_h: expected > 0 (the IMU's noise, KF-GINS [imunoise])");
  o = s.options;
  o.start_sow_s = 604800.0;
  EXPECT_EQ(o.Validate(), "start_sow_s: expected -1 or seconds of week in [0, 604800)");
  o = s.options;
  o.end_sow_s = 1000.0;
  EXPECT_EQ(o.Validate(), "end_sow_s: expected after start_sow_s");
  o = s.options;
  o.initial_sigma_att_deg(2) = 0.0;
  EXPECT_EQ(o.Validate(), "initial_sigma_att_deg: expected 3 sigmas > 0");
  o = s.options;
  o.bias_corr_time_h = 0.0;
  EXPECT_EQ(o.Validate(), "bias_corr_time_h: expected > 0");
  EXPECT_EQ(s.options.Validate(), "");

  o = s.options;
  o.start_sow_s = 999.0;
  EXPECT_EQ(
      Error([&] { (void)KfGinsToDataset(s.files, o); }),
      s.files.imu + ": start_sow_s 999 s is before the first IMU row (line 1) (GPS week 2200)");
  o = s.options;
  o.gps_week = 2199;  // the .nav's week is 2200: the truth lies a week later
  EXPECT_EQ(Error([&] { (void)KfGinsToDataset(s.files, o); }),
            s.files.nav +
                ": the truth (GPS week 2200 on line 1) does not overlap the IMU rows, read in GPS "
                "week 2199");
  // The repeated IMU row refused when the options say so.
  o = s.options;
  o.imu.repeated = RepeatedRows::kRefuse;
  EXPECT_NE(Error([&] { (void)KfGinsToDataset(s.files, o); }).find(s.files.imu + ":202:1:"),
            std::string::npos);
}

}  // namespace
}  // namespace seanav::logs

namespace seanav::logs {
namespace {

// A configuration in KF-GINS's layout (its dataset/kf-gins.yaml's keys), with our own numbers.
const char* kConfig =
    "imupath: \"./data/imu.txt\"\n"
    "gnsspath: \"./data/gnss.txt\"\n"
    "outputpath: \"./out\"\n"
    "imudatalen: 7\n"
    "imudatarate: 100\n"
    "starttime: 1000.5\n"
    "endtime: -1\n"
    "initpos: [ 30.5, 114.25, 21.5 ]\n"
    "initvel: [ 1.0, -2.0, 0.5 ]\n"
    "initatt: [ 0.5, -2.0, 185.0 ]\n"
    "initgyrbias: [ 0, 0, 0 ]\n"
    "initaccbias: [ 0, 0, 0 ]\n"
    "initgyrscale: [ 0, 0, 0 ]\n"
    "initaccscale: [ 0, 0, 0 ]\n"
    "initposstd: [ 0.01, 0.02, 0.03 ]\n"
    "initvelstd: [ 0.004, 0.005, 0.006 ]\n"
    "initattstd: [ 0.01, 0.01, 0.05 ]\n"
    "imunoise:\n"
    "  arw: [0.003, 0.004, 0.003]\n"
    "  vrw: [0.03, 0.03, 0.03]\n"
    "  gbstd: [0.027, 0.027, 0.027]\n"
    "  abstd: [15.0, 15.0, 15.0]\n"
    "  gsstd: [300.0, 300.0, 300.0]\n"
    "  asstd: [300.0, 300.0, 300.0]\n"
    "  corrtime: 4.0\n"
    "antlever:  [ 0.136, -0.301, -0.184 ]\n";

TEST(KfGinsConfig, MapsKfGinsKeysOntoTheOptions) {
  const KfGinsConfig c = ReadKfGinsConfig(Write("kf-gins.yaml", kConfig), "truth.nav");
  EXPECT_EQ(c.files.imu, "./data/imu.txt");
  EXPECT_EQ(c.files.gnss, "./data/gnss.txt");
  EXPECT_EQ(c.files.nav, "truth.nav");
  const KfGinsOptions& o = c.options;
  EXPECT_EQ(o.imu.rate_hz, 100.0);
  EXPECT_EQ(o.start_sow_s, 1000.5);
  EXPECT_EQ(o.end_sow_s, -1.0);
  EXPECT_FALSE(o.initial_from_truth);  // KF-GINS starts from its config's state
  EXPECT_EQ(o.initial_pos_deg_deg_m, Eigen::Vector3d(30.5, 114.25, 21.5));
  EXPECT_EQ(o.initial_vel_n_m_s, Eigen::Vector3d(1.0, -2.0, 0.5));
  EXPECT_EQ(o.initial_rpy_deg, Eigen::Vector3d(0.5, -2.0, 185.0));
  EXPECT_EQ(o.initial_sigma_pos_m, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(o.initial_sigma_att_deg, Eigen::Vector3d(0.01, 0.01, 0.05));
  EXPECT_EQ(o.arw_deg_sqrt_h, 0.004);  // the largest axis, and a note says so
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("imunoise.arw: the axes differ"), std::string::npos) << c.notes[0];
  EXPECT_EQ(o.vrw_m_s_sqrt_h, 0.03);
  EXPECT_EQ(o.gyro_bias_std_deg_h, 0.027);
  EXPECT_EQ(o.accel_bias_std_mgal, 15.0);
  EXPECT_EQ(o.gyro_scale_std_ppm, 300.0);
  EXPECT_EQ(o.bias_corr_time_h, 4.0);
  EXPECT_EQ(o.lever_arm_b_m, Eigen::Vector3d(0.136, -0.301, -0.184));
}

TEST(KfGinsConfig, RefusesWhatItCannotHonour) {
  std::string scale = kConfig;
  scale.replace(scale.find("initgyrscale: [ 0, 0, 0 ]"), 25, "initgyrscale: [ 0, 50, 0 ]");
  const std::string p = Write("scale.yaml", scale);
  EXPECT_EQ(Error([&] { (void)ReadKfGinsConfig(p); }),
            p + ":13: initgyrscale: initial scale-factor errors and their sigmas are not states "
                "in seanav yet (give 0, or leave the key out)");
  const std::string q = Write("unknown.yaml", std::string(kConfig) + "gnssvel: true\n");
  EXPECT_NE(
      Error([&] { (void)ReadKfGinsConfig(q); }).find(q + ":27: kf-gins: unknown key 'gnssvel'"),
      std::string::npos);
  std::string len = kConfig;
  len.replace(len.find("imudatalen: 7"), 13, "imudatalen: 9");
  const std::string r = Write("len.yaml", len);
  EXPECT_EQ(Error([&] { (void)ReadKfGinsConfig(r); }),
            r + ":4: imudatalen: expected 7 or 8 (columns)");
}

}  // namespace
}  // namespace seanav::logs
