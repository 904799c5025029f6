// Aiding from the platform's motion (solvers/aiding.h, core/stationarity.h) on simulated data:
//  - at sea, in sea states 0-4, a vessel moored for 60 s and then under way at 6 m/s through a
//    turn and a 60 s GNSS outage: no window under way is ever found still or at rest (a ZUPT
//    there would be wrong), and in a flat calm the moored minute is;
//  - a car-like start with a consumer IMU (60 s parked, then driving), model-matched, 20 seeds:
//    the filter's heading stays consistent at rest only with the heading held there (the EKF
//    otherwise finds heading information at rest that does not exist);
//  - the non-holonomic constraint refused for a vessel, and on a calm voyage declared a land
//    vehicle (where it holds exactly) cutting the cross-track drift in an outage.
#include "seanav/solvers/aiding.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "seanav/eval/dropped.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"

namespace seanav {
namespace {

namespace fs = std::filesystem;

sim::Scenario FromYaml(const std::string& name, const std::string& yaml) {
  const fs::path p = fs::temp_directory_path() /
                     ("seanav_aiding_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << yaml;
  return sim::LoadScenario(p.string());
}

// Moored 60 s, then gathering way to 6 m/s, a 90 deg turn, and a 60 s GNSS outage under way.
sim::Scenario Mooring(int sea_state) {
  std::string yaml =
      "name: mooring\n"
      "description: moored, then under way\n"
      "excites: nothing at the mooring\n"
      "earth: wgs84\n"
      "origin: {lat_deg: 59.0, lon_deg: 10.5, h_m: 0.0}\n"
      "gnss: {rate_hz: 1, lever_arm_m: [0, 0, -3], sigma_pos_m: [1.5, 1.5, 3], velocity: true,\n"
      "       sigma_vel_m_s: [0.02, 0.02, 0.04], errors: {outages_s: [[200, 260]]}}\n"
      "segments:\n"
      "  - {type: cruise, duration_s: 60}\n"
      "  - {type: speed, to_m_s: 6.0, duration_s: 60}\n"
      "  - {type: turn, angle_deg: 90, rate_deg_s: 2}\n"
      "  - {type: cruise, duration_s: 200}\n";
  if (sea_state == 1)
    yaml += "sea_state: {hs_m: 0.05, tp_s: 2.0, direction_deg: 30}\n";
  else if (sea_state >= 2)
    yaml += "sea_state: {number: " + std::to_string(sea_state) + ", direction_deg: 30}\n";
  return FromYaml("mooring" + std::to_string(sea_state), yaml);
}

double TruthSpeedAt(const Dataset& d, TimeNs t) {
  // truth.csv at 10 Hz: the row nearest t.
  std::size_t best = 0;
  for (std::size_t i = 0; i < d.truth.size(); ++i)
    if (std::llabs(d.truth[i].t - t) < std::llabs(d.truth[best].t - t)) best = i;
  return d.truth[best].v_n.norm();
}

// The largest true speed (m/s, 3-D) over (a, b] from truth.csv (10 Hz).
double MaxTruthSpeed(const Dataset& d, TimeNs a, TimeNs b) {
  double m = 0.0;
  for (const TruthRecord& r : d.truth)
    if (r.t > a && r.t <= b) m = std::max(m, r.v_n.norm());
  return m;
}

TEST(Aiding, AtSeaNoWindowUnderWayIsStillInSeaStatesZeroToFour) {
  const double zupt_sigma = AidingOptions{}.zero_velocity_sigma;
  for (int ss = 0; ss <= 4; ++ss) {
    int underway = 0, false_still = 0, moored = 0, moored_rest = 0;
    double rest_speed = 0.0;  // the largest true speed inside a window taken as at rest
    for (std::uint64_t seed = 0; seed < 2; ++seed) {
      sim::SimulationOptions so;
      so.seed = seed;
      const Dataset d = sim::Simulate(Mooring(ss), so);
      ASSERT_EQ(d.info.platform, Platform::kVessel);
      const StationarityOptions o = AidingOptions{}.Stationarity(d.info.platform);
      EXPECT_FALSE(o.imu_only);
      const std::vector<RestWindow> w = DetectRest(d, o);
      std::size_t j = 0;
      for (TimeNs a = d.info.initial.t; a + SecondsToNs(1.0) <= d.imu.back().t;
           a += SecondsToNs(1.0)) {
        const bool found = j < w.size() && w[j].t_start == a;
        const bool rest = found && w[j].rest;
        if (found) ++j;
        if (rest) {
          rest_speed = std::max(rest_speed, MaxTruthSpeed(d, a, a + SecondsToNs(1.0)));
        }
        const double v = TruthSpeedAt(d, a + SecondsToNs(0.5));
        if (v > 0.5) {
          ++underway;
          false_still += found;
        } else if (NsToSeconds(a) < 59.0) {
          ++moored;
          moored_rest += rest;
        }
      }
    }
    std::printf(
        "[figure] sea state %d: %d of %d windows under way found still; %d of %d moored "
        "windows at rest, true speed there at most %.3f m/s\n",
        ss, false_still, underway, moored_rest, moored, rest_speed);
    EXPECT_EQ(false_still, 0) << "sea state " << ss;
    EXPECT_GT(underway, 550) << "sea state " << ss;
    // Where a window is taken as at rest the hull moves by no more than the ZUPT allows: in
    // waves the moored vessel is at rest only in the mean, and when it gathers way it creeps at
    // first more slowly than its GNSS resolves (measured: up to 0.069 m/s in the window before
    // the GNSS tells, 3.5 of the ZUPT's sigmas).
    EXPECT_LT(rest_speed, 4.0 * zupt_sigma) << "sea state " << ss;
    // A flat calm: the moored minute is at rest (most windows; the GNSS speed noise, 0.02 and
    // 0.04 m/s, stays under 0.1 m/s in 3-D nearly always).
    if (ss == 0) {
      EXPECT_GT(moored_rest, moored * 8 / 10);
    }
  }
}

// A car-like start: 60 s parked, then off to 8 m/s; consumer IMU, RTK-like GNSS at 4 Hz.
sim::Scenario Park() {
  return FromYaml(
      "park",
      "name: park\n"
      "description: parked, then driving off\n"
      "excites: nothing while parked; heading once moving\n"
      "earth: wgs84\n"
      "origin: {lat_deg: 40.1, lon_deg: -105.1, h_m: 1600.0}\n"
      "initial: {speed_m_s: 0.0, heading_deg: -6.0}\n"
      "gnss: {rate_hz: 4, lever_arm_m: [0.0, -0.05, 0.0], sigma_pos_m: [0.02, 0.02, 0.02],\n"
      "       velocity: true, sigma_vel_m_s: [0.05, 0.05, 0.05]}\n"
      "initial_sigma: {pos_m: [0.05, 0.05, 0.1], vel_m_s: [0.05, 0.05, 0.05], att_deg: [2, 2, "
      "10]}\n"
      "segments:\n"
      "  - {type: cruise, duration_s: 60}\n"
      "  - {type: speed, to_m_s: 8.0, duration_s: 20}\n"
      "  - {type: cruise, duration_s: 10}\n");
}

TEST(Aiding, HoldingTheHeadingAtRestKeepsTheFilterConsistent) {
  const sim::Scenario sc = Park();
  const sim::VoyageCache cache(sc);
  const int seeds = 20;
  double nees_hold = 0.0, nees_free = 0.0, sigma_hold = 0.0, sigma_free = 0.0;
  int zupts = 0;
  for (int s = 0; s < seeds; ++s) {
    sim::SimulationOptions so;
    so.imu_grade = "consumer";
    so.seed = static_cast<std::uint64_t>(s);
    const Dataset d = sim::Simulate(cache, so);
    FilterOptions free = EskfOptions();
    free.hold_heading_at_rest = false;
    for (const bool hold : {true, false}) {
      const Trajectory t = RunFilter(d, hold ? EskfOptions() : free);
      const eval::ErrorSeries e = eval::ComputeErrors(t, d);
      // The last epoch before 59 s: still parked.
      std::size_t k = 0;
      while (k + 1 < t.epochs.size() && t.epochs[k + 1].t <= SecondsToNs(59.0)) ++k;
      const double yaw = e.epochs[k].phi_n(2), var = t.epochs[k].P(kAtt + 2, kAtt + 2);
      (hold ? nees_hold : nees_free) += yaw * yaw / var / seeds;
      (hold ? sigma_hold : sigma_free) += std::sqrt(var) / seeds;
      if (hold)
        for (const Innovation& in : t.innovations) zupts += in.kind == "zero_velocity";
    }
  }
  std::printf(
      "[figure] parked 59 s, 20 seeds: yaw NEES %.2f with the heading held (mean sigma "
      "%.2f deg), %.2f without (%.2f deg); %d ZUPTs\n",
      nees_hold, sigma_hold * 180 / M_PI, nees_free, sigma_free * 180 / M_PI, zupts);
  // 20 seeds: the mean of 20 chi-square(1) has a standard deviation of 0.32.
  EXPECT_LT(nees_hold, 1.7);
  EXPECT_GT(nees_free, 2.0);                // measured 3.5 (the sigma falls from 10 to 6 deg)
  EXPECT_GT(sigma_hold * 180 / M_PI, 9.0);  // the initial 10 deg: nothing at rest shows it
  EXPECT_GT(zupts, 20 * 20);
}

TEST(Aiding, TheNonholonomicConstraintIsRefusedForAVesselAndHoldsForACar) {
  // A calm voyage with the IMU at the rotation centre moves along its body x: the constraint
  // holds exactly there. 60 s of GNSS withheld on the straight leg.
  sim::Scenario sc =
      FromYaml("straight",
               "name: straight\n"
               "description: a calm straight run\n"
               "excites: little\n"
               "earth: wgs84\n"
               "origin: {lat_deg: 59.0, lon_deg: 10.5, h_m: 0.0}\n"
               "initial: {speed_m_s: 6.0, heading_deg: 45.0}\n"
               "gnss: {rate_hz: 1, sigma_pos_m: [1.5, 1.5, 3], velocity: true,\n"
               "       sigma_vel_m_s: [0.05, 0.05, 0.1], errors: {outages_s: [[240, 300]]}}\n"
               "segments:\n"
               "  - {type: cruise, duration_s: 60}\n"
               "  - {type: turn, angle_deg: 60, rate_deg_s: 3}\n"
               "  - {type: turn, angle_deg: -90, rate_deg_s: 3}\n"
               "  - {type: cruise, duration_s: 200}\n");
  sim::SimulationOptions so;
  so.imu_grade = "consumer";
  Dataset d = sim::Simulate(sc, so);
  FilterOptions nhc = EskfOptions(), free = EskfOptions();
  nhc.aiding.nonholonomic = true;
  nhc.dense_output = free.dense_output = true;
  EXPECT_THROW(RunFilter(d, nhc), std::invalid_argument);  // a vessel
  d.info.platform = Platform::kLand;
  const Trajectory with = RunFilter(d, nhc), without = RunFilter(d, free);
  int rows = 0;
  for (const Innovation& in : with.innovations) rows += in.kind == "nonholonomic";
  EXPECT_GT(rows, 4 * 300);  // 4 Hz where the turn rate is below 20 deg/s: everywhere
  // The largest cross-track error in the outage (across the true course), from the truth.
  const auto worst = [&](const Trajectory& t) {
    double m = 0.0;
    const eval::ErrorSeries e = eval::ComputeDenseErrors(t, d.truth, d.info.earth);
    for (const eval::EpochError& x : e.epochs) {
      if (x.t <= SecondsToNs(240.0) || x.t > SecondsToNs(300.0)) continue;
      const TruthRecord* r = nullptr;
      for (const TruthRecord& q : d.truth)
        if (std::llabs(q.t - x.t) <= SecondsToNs(0.05)) r = &q;
      if (!r) continue;
      const Eigen::Vector2d across = Eigen::Vector2d(-r->v_n.y(), r->v_n.x()).normalized();
      m = std::max(m, std::abs(across.dot(x.dp_n.head<2>())));
    }
    return m;
  };
  const double w_nhc = worst(with), w_free = worst(without);
  std::printf(
      "[figure] 60 s outage, consumer IMU: largest cross-track error %.2f m with the "
      "non-holonomic constraint, %.2f m without\n",
      w_nhc, w_free);
  EXPECT_LT(w_nhc, 0.5 * w_free);
}

}  // namespace
}  // namespace seanav
