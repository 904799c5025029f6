// IMU fault detection (core/imu_faults.h) against faults injected by hand and by the simulator
// (scenario key imu_faults), and no false positives on clean simulated data sets.
#include "seanav/core/imu_faults.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "seanav/sim/provenance.h"
#include "seanav/sim/simulate.h"

namespace seanav {
namespace {

constexpr TimeNs kDt = 10'000'000;  // 100 Hz

// Rows with noise on every axis; gyro_z rises above 1 rad/s between rows 2000 and 2100.
std::vector<ImuSample> NoisyRows(int n) {
  std::mt19937_64 gen(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<ImuSample> rows(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    ImuSample& s = rows[static_cast<std::size_t>(k)];
    s.t = (k + 1) * kDt;
    for (int a = 0; a < 3; ++a) {
      s.w_b(a) = noise(gen);
      s.f_b(a) = noise(gen) + (a == 2 ? -9.81 : 0.0);
    }
    if (k >= 2000 && k < 2100) s.w_b(2) += 1.0;
  }
  return rows;
}

TEST(ImuFaults, InjectedByHandAreListedWithTheirTimesAndRows) {
  std::vector<ImuSample> rows = NoisyRows(5000);
  // Saturation: gyro_z clipped at 0.5 rad/s where it rose to 1 (rows 2000-2099).
  for (ImuSample& s : rows) s.w_b(2) = std::min(s.w_b(2), 0.5);
  // Stuck: accel_x holds row 3000's value for 50 rows.
  for (int k = 3001; k < 3050; ++k) rows[static_cast<std::size_t>(k)].f_b(0) = rows[3000].f_b(0);
  // Gap: rows 1000-1299 (t in (10.00, 13.00] s) dropped.
  rows.erase(rows.begin() + 1000, rows.begin() + 1300);
  const auto check = [&](const ImuFaultReport& r) {
    ASSERT_EQ(r.faults.size(), 3u);
    EXPECT_EQ(r.nominal_interval, kDt);
    const ImuFault& g = r.faults[0];
    EXPECT_EQ(g.type, ImuFaultType::kGap);
    EXPECT_EQ(g.start, 1000 * kDt);  // the last row before it, at 10.00 s
    EXPECT_EQ(g.end, 1301 * kDt);
    EXPECT_EQ(g.rows, 300u);
    EXPECT_EQ(g.row, 1000u);
    const ImuFault& s = r.faults[1];
    EXPECT_EQ(s.type, ImuFaultType::kSaturated);
    EXPECT_EQ(s.axis, 2);
    EXPECT_EQ(s.rows, 100u);
    EXPECT_EQ(s.start, 2001 * kDt);
    EXPECT_EQ(s.value, 0.5);
    const ImuFault& k = r.faults[2];
    EXPECT_EQ(k.type, ImuFaultType::kStuck);
    EXPECT_EQ(k.axis, 3);
    EXPECT_EQ(k.rows, 50u);
    EXPECT_EQ(k.start, 3001 * kDt);
    EXPECT_EQ(k.end, 3050 * kDt);
  };
  // The range unknown (saturation at the axis' largest value) and given.
  check(DetectImuFaults(rows, 0));
  ImuFaultOptions o;
  o.gyro_range = 0.5;
  o.nominal_interval = kDt;
  check(DetectImuFaults(rows, 0, o));
  EXPECT_EQ(FormatImuFault(DetectImuFaults(rows, 0).faults[0], 0),
            "gap: 3.010 s from 10.000 s to 13.010 s, 300 samples missing");
  // A range above the clipped value finds no saturation; the run is then a stuck axis.
  o.gyro_range = 0.6;
  const ImuFaultReport r = DetectImuFaults(rows, 0, o);
  EXPECT_EQ(r.Count(ImuFaultType::kSaturated), 0u);
  EXPECT_EQ(r.Count(ImuFaultType::kStuck), 2u);
  // A step of 3 x nominal is not a gap, 3.5 x is; all rows equal is no stuck axis.
  std::vector<ImuSample> flat(100);
  for (std::size_t k = 0; k < flat.size(); ++k) flat[k].t = static_cast<TimeNs>(k + 1) * kDt;
  EXPECT_TRUE(DetectImuFaults(flat, 0).faults.empty());
  for (std::size_t k = 50; k < flat.size(); ++k) flat[k].t += 2 * kDt;
  o = ImuFaultOptions{};
  o.nominal_interval = kDt;
  EXPECT_EQ(DetectImuFaults(flat, 0, o).Count(ImuFaultType::kGap), 0u);
  for (std::size_t k = 50; k < flat.size(); ++k) flat[k].t += kDt / 2;
  EXPECT_EQ(DetectImuFaults(flat, 0, o).Count(ImuFaultType::kGap), 1u);
  o.gap_factor = 1.0;
  EXPECT_THROW(DetectImuFaults(flat, 0, o), std::invalid_argument);
}

std::string ScenarioPath(const std::string& name) {
  return std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml";
}

// coastal's first 370 s (a cruise, a 45 deg turn, a cruise) in sea state 4.
sim::Scenario ShortCoastal() {
  sim::Scenario sc = sim::LoadScenario(ScenarioPath("coastal"));
  sc.segments.resize(3);
  return sc;
}

TEST(ImuFaults, SimulatedFaultsAreFoundAndCleanDataHaveNone) {
  sim::Scenario sc = ShortCoastal();
  sim::SimulationOptions so;
  so.truth_rate_hz = 1.0;
  so.seed = 2;
  // Clean data sets, matched and realistic: no faults.
  for (const char* name : {"coastal", "paper_turn", "harbour"}) {
    sim::Scenario s = std::string(name) == "coastal" ? sc : sim::LoadScenario(ScenarioPath(name));
    const sim::VoyageCache cache(s);
    for (const char* model : {"matched", "realistic"}) {
      so.model = model;
      const Dataset d = sim::Simulate(cache, so);
      const ImuFaultReport r = DetectImuFaults(d.imu, d.info.initial.t);
      EXPECT_TRUE(r.faults.empty()) << name << " " << model << ": "
                                    << (r.faults.empty() ? "" : FormatImuFault(r.faults[0], 0));
      EXPECT_EQ(r.nominal_interval, kDt);
    }
  }
  // Injected: a 3 s gap, accel_z clipped at 5 m/s^2 (|f_z| is near g throughout), gyro_x stuck.
  using T = sim::ImuFaultSpec::Type;
  sc.imu_faults = {{T::kGap, -1, 100.0, 3.0, 0.0},
                   {T::kSaturation, 5, 150.0, 5.0, 5.0},
                   {T::kStuck, 0, 250.0, 2.0, 0.0}};
  so.model = "realistic";
  const Dataset d = sim::Simulate(sc, so);
  const TimeNs t0 = d.info.initial.t;
  const ImuFaultReport r = DetectImuFaults(d.imu, t0);
  ASSERT_EQ(r.faults.size(), 3u);
  for (const ImuFault& f : r.faults) std::printf("[figure] %s\n", FormatImuFault(f, t0).c_str());
  EXPECT_EQ(r.faults[0].type, ImuFaultType::kGap);
  EXPECT_EQ(r.faults[0].start - t0, 100 * kNsPerSecond);
  EXPECT_EQ(r.faults[0].end - t0, 103 * kNsPerSecond + kDt);
  EXPECT_EQ(r.faults[0].rows, 300u);
  EXPECT_EQ(r.faults[1].type, ImuFaultType::kSaturated);
  EXPECT_EQ(r.faults[1].axis, 5);
  EXPECT_EQ(r.faults[1].rows, 500u);
  EXPECT_EQ(r.faults[1].value, -5.0);
  EXPECT_EQ(r.faults[1].start - t0, 150 * kNsPerSecond + kDt);
  EXPECT_EQ(r.faults[2].type, ImuFaultType::kStuck);
  EXPECT_EQ(r.faults[2].axis, 0);
  EXPECT_EQ(r.faults[2].rows, 200u);
  EXPECT_EQ(r.faults[2].start - t0, 250 * kNsPerSecond + kDt);
  // The matched data set has none (realistic mode only); the record lists them.
  so.model = "matched";
  EXPECT_TRUE(DetectImuFaults(sim::Simulate(sc, so).imu, t0).faults.empty());
  const sim::Provenance p = sim::ReadProvenance(d.info);
  ASSERT_EQ(p.imu_faults.size(), 3u);
  EXPECT_EQ(p.imu_faults[1].range, 5.0);
  EXPECT_EQ(p.imu_faults[2].axis, 0);
}

}  // namespace
}  // namespace seanav
