// The rest detector (core/stationarity.h) on rows made here: a vehicle parked with its engine
// shaking the IMU at 35 Hz, then creeping at a constant 0.3 m/s (which the IMU cannot tell from
// rest, the GNSS can), then accelerating; and the same parked rows in a GNSS outage, where a
// land vehicle's detector takes the IMU's word and a vessel's does not. The ZARU's measurement
// (the window's mean gyro reading) against the bias put into the rows.
#include "seanav/core/stationarity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace seanav {
namespace {

constexpr double kG = 9.80;
const Eigen::Vector3d kBias(0.002, -0.001, -0.003);  // rad/s, plus the Earth rate below
const Eigen::Vector3d kEarth(5.6e-5, 0.0, -4.7e-5);  // rad/s in b (40 deg N, level, north)

// 100 Hz rows: [0, 30) s parked (35 Hz vibration of 0.05 rad/s about y, 0.1 m/s^2 on z, white
// noise), [30, 50) s creeping at 0.3 m/s (the same rows: a constant velocity leaves no trace in
// an IMU), [50, 60) s accelerating at 0.5 m/s^2 with a 0.1 Hz swell of 0.2 m/s^2 on it. GNSS at
// 4 Hz with velocity; fixes from `outage_from` to `outage_to` withheld.
Dataset Drive(double outage_from = 1e9, double outage_to = 1e9) {
  Dataset d;
  d.info.imu_rate_hz = 100.0;
  d.info.imu_noise.gyro_noise = 1e-4;
  d.info.gnss.rate_hz = 4.0;
  d.info.gnss.velocity = true;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 1; k <= 6000; ++k) {
    const double t = 0.01 * k;
    ImuSample s;
    s.t = SecondsToNs(t);
    const double vib = std::sin(2.0 * M_PI * 35.0 * t);
    s.w_b = kBias + kEarth + Eigen::Vector3d(0.0, 0.05 * vib, 0.0) +
            Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-3;
    s.f_b =
        Eigen::Vector3d(0.0, 0.0, -kG + 0.1 * vib) + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.01;
    if (t >= 50.0) s.f_b.x() += 0.5 + 0.2 * std::sin(2.0 * M_PI * 0.1 * (t - 50.0));
    d.imu.push_back(s);
  }
  for (int k = 1; k <= 240; ++k) {
    const double t = 0.25 * k;
    if (t >= outage_from && t < outage_to) continue;
    GnssFix f;
    f.t = SecondsToNs(t);
    f.has_velocity = true;
    f.sigma_vel = Eigen::Vector3d::Constant(0.02);
    const double v = t < 30.0 ? 0.0 : t < 50.0 ? 0.3 : 0.3 + 0.5 * (t - 50.0);
    f.v_n = Eigen::Vector3d(v, 0.0, 0.0) + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.01;
    d.gnss.push_back(f);
  }
  return d;
}

TEST(Stationarity, ParkedIsAtRestCreepingAndDrivingAreNot) {
  const Dataset d = Drive();
  const std::vector<RestWindow> w =
      DetectRest(d, StationarityOptions::ForPlatform(Platform::kLand));
  int parked = 0, rest = 0;
  for (const RestWindow& r : w) {
    // Only parked windows: creeping at 0.3 m/s, and a steady acceleration with its slow swell,
    // are calm to the IMU's block means (a constant velocity or force leaves no spread), but not
    // to the GNSS (0.3 m/s is 15 of its sigmas: not even still).
    EXPECT_LE(r.t_end, SecondsToNs(30.0)) << NsToSeconds(r.t_end);
    // At rest, but for the stay's first and last windows (their neighbours must be at rest too).
    const bool inner = r.t_start > SecondsToNs(0.5) && r.t_end < SecondsToNs(29.5);
    EXPECT_EQ(r.rest, inner) << NsToSeconds(r.t_end);
    EXPECT_TRUE(r.gnss_confirmed);
    ++parked;
    rest += r.rest;
    // The ZARU's measurement: the bias plus the Earth rate, to the mean's own noise (the 35 Hz
    // vibration averages out over the window's 35 cycles).
    EXPECT_LT((r.mean_w_b - kBias - kEarth).norm(), 5e-4) << r.mean_w_b.transpose();
    EXPECT_GT(r.var_mean_w_b.minCoeff(), 0.0);
    // The vibration is in the rows' spread, so in the mean's stated variance on y.
    EXPECT_GT(r.var_mean_w_b.y(), 10.0 * r.var_mean_w_b.x());
  }
  EXPECT_EQ(parked, 30);  // windows (0, 1] ... (29, 30]
  EXPECT_EQ(rest, 28);
}

TEST(Stationarity, InAnOutageTheLandDetectorTrustsTheImuAndTheVesselsDoesNot) {
  const Dataset d = Drive(10.0, 40.0);
  const std::vector<RestWindow> land =
      DetectRest(d, StationarityOptions::ForPlatform(Platform::kLand));
  int imu_only = 0;
  // Without GNSS the creeping (30-40 s) is rest to the IMU alone: that is what imu_only means,
  // and why a vessel's detector never trusts it.
  for (const RestWindow& r : land) imu_only += !r.gnss_confirmed;
  EXPECT_GE(imu_only, 25);  // (10, 40] without fixes, the first second still spoken for
  StationarityOptions vessel = StationarityOptions::ForPlatform(Platform::kVessel);
  vessel.gyro_threshold_rad_s = 0.01;  // the land thresholds: only imu_only differs
  vessel.accel_threshold_m_s2 = 0.2;
  for (const RestWindow& r : DetectRest(d, vessel)) EXPECT_TRUE(r.gnss_confirmed);
  // The vessel's own thresholds take no window of a shaking engine.
  EXPECT_TRUE(DetectRest(d, StationarityOptions::ForPlatform(Platform::kVessel)).empty());
}

TEST(Stationarity, NoisyGnssMakesStillWindowsNotRestOnes) {
  // A receiver whose velocity sigma is 0.2 m/s cannot tell 0.3 m/s from rest (4 sigma of the
  // mean of a window's four fixes: 0.4 m/s): the creeping windows are still (no heading
  // information) but not at rest (no ZUPT).
  Dataset d = Drive();
  for (GnssFix& f : d.gnss) f.sigma_vel = Eigen::Vector3d::Constant(0.2);
  int still_creeping = 0;
  for (const RestWindow& r : DetectRest(d, StationarityOptions::ForPlatform(Platform::kLand))) {
    if (r.t_start >= SecondsToNs(30.0)) {
      EXPECT_FALSE(r.rest) << NsToSeconds(r.t_end);
      EXPECT_LE(r.t_end, SecondsToNs(50.0));
      ++still_creeping;
    }
  }
  EXPECT_GE(still_creeping, 18);
}

TEST(Stationarity, OptionsAreChecked) {
  StationarityOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.block_s = 0.8;  // more than half the window
  EXPECT_NE(o.Validate().find("block"), std::string::npos);
  o = StationarityOptions{};
  o.gyro_threshold_rad_s = -1.0;
  EXPECT_NE(o.Validate().find("gyro"), std::string::npos);
  EXPECT_THROW(DetectRest(Drive(), o), std::invalid_argument);
  EXPECT_FALSE(StationarityOptions::ForPlatform(Platform::kUnknown).imu_only);
  EXPECT_TRUE(StationarityOptions::ForPlatform(Platform::kLand).imu_only);
}

}  // namespace
}  // namespace seanav
