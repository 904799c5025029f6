// Alignment at sea (solvers/alignment.h) against the simulator's truth: noise-free data must
// give the true attitude during a manoeuvre, noisy data a yaw error within its sigma, levelling
// a tilt within its wave-induced bound, and straight cruise must be seen as degenerate.
#include "seanav/solvers/alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "seanav/core/so3.h"
#include "seanav/sim/scenario.h"
#include "seanav/sim/simulate.h"

namespace seanav {
namespace {

using sim::LoadScenario;
using sim::Scenario;
using sim::SimulationOptions;

Scenario Load(const std::string& name) {
  return LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml");
}

/// coastal_cold_start shortened to 20 s of cruise, its 45 deg turn at 1 deg/s and 30 s of
/// cruise: WGS-84, waves, an IMU 5 m forward of the rotation centre, a 5 m antenna mast.
Scenario CoastalTurn() {
  Scenario sc = Load("coastal_cold_start");
  sc.segments.resize(3);
  sc.segments[0].duration = 20.0;
  sc.segments[2].duration = 30.0;
  return sc;
}

/// Sensors without errors: a perfect IMU and GNSS sigmas of 1 um (the simulator's noise is the
/// sigma times a unit normal draw).
void MakeNoiseFree(Scenario* sc, SimulationOptions* so) {
  so->imu_grade = "perfect";
  sc->gnss.sigma_pos = Eigen::Vector3d::Constant(1e-6);
  sc->gnss.sigma_vel = Eigen::Vector3d::Constant(1e-6);
}

const TruthRecord& TruthAt(const Dataset& d, TimeNs t) {
  for (const TruthRecord& r : d.truth)
    if (r.t == t) return r;
  ADD_FAILURE() << "no truth at " << NsToSeconds(t);
  return d.truth.front();
}

/// phi_n: the attitude error true (-) estimate, rad (north, east, down).
Eigen::Vector3d AttitudeError(const Dataset& d, const AlignmentResult& r) {
  const TruthRecord& x = TruthAt(d, r.initial.t);
  return so3::LogQuat(Eigen::Quaterniond(x.q_nb * r.initial.q_nb.conjugate()));
}

double YawError(const Dataset& d, const AlignmentResult& r) {
  const TruthRecord& x = TruthAt(d, r.initial.t);
  const double a = so3::EulerFromMatrix(x.q_nb.toRotationMatrix()).yaw -
                   so3::EulerFromMatrix(r.initial.q_nb.toRotationMatrix()).yaw;
  return std::atan2(std::sin(a), std::cos(a));
}

AlignmentOptions Wahba(double window) {
  AlignmentOptions o;
  o.method = AlignmentMethod::kWahba;
  o.window = window;
  return o;
}

// Noise-free, during the turn: the velocity form (WGS-84, lever arm, waves) and the position
// form (the same fixes stripped of their velocity) recover the attitude; position and velocity
// of the IMU come back from the antenna's.
TEST(Alignment, WahbaRecoversTheTrueAttitudeInATurnWithoutNoise) {
  Scenario sc = CoastalTurn();
  SimulationOptions so;
  MakeNoiseFree(&sc, &so);
  const Dataset d = sim::Simulate(sc, so);
  const AlignmentResult r = Align(d, Wahba(60.0));
  ASSERT_EQ(r.used, AlignmentMethod::kWahba) << r.note;
  EXPECT_TRUE(r.velocity_form);
  EXPECT_EQ(r.t_end, SecondsToNs(60.0));
  const Eigen::Vector3d e = AttitudeError(d, r);
  std::printf("[figure] noise-free wahba (velocity form) attitude error %.2e rad\n", e.norm());
  EXPECT_LT(e.norm(), 2e-5);  // 0.001 deg
  const TruthRecord& x = TruthAt(d, r.t_end);
  EXPECT_LT(earth::NedDifference(r.initial.pos, x.pos).norm(), 1e-4);
  EXPECT_LT((r.initial.v_n - x.v_n).norm(), 1e-4);

  Dataset p = d;
  for (GnssFix& f : p.gnss) f.has_velocity = false;
  const AlignmentResult rp = Align(p, Wahba(60.0));
  ASSERT_EQ(rp.used, AlignmentMethod::kWahba) << rp.note;
  EXPECT_FALSE(rp.velocity_form);
  const Eigen::Vector3d ep = AttitudeError(p, rp);
  std::printf("[figure] noise-free wahba (position form) attitude error %.2e rad\n", ep.norm());
  EXPECT_LT(ep.norm(), 5e-5);  // the Coriolis term from differenced positions
  EXPECT_LT((rp.initial.v_n - x.v_n).norm(), 1e-2);
}

// The paper's flat-Earth manoeuvre from rest, position-only GNSS: speed-up and the first turn.
TEST(Alignment, WahbaPositionFormInFlatEarth) {
  Scenario sc = Load("paper_turn");
  SimulationOptions so;
  MakeNoiseFree(&sc, &so);
  const Dataset d = sim::Simulate(sc, so);
  const AlignmentResult r = Align(d, Wahba(60.0));
  ASSERT_EQ(r.used, AlignmentMethod::kWahba) << r.note;
  EXPECT_FALSE(r.velocity_form);
  EXPECT_LT(AttitudeError(d, r).norm(), 1e-5);
  EXPECT_LT((r.initial.v_n - TruthAt(d, r.t_end).v_n).norm(), 1e-4);
}

// With the industrial IMU and the scenario's GNSS noise (model-matched), over 12 seeds: the
// yaw error normalized by its reported sigma has an RMS near 1 (the sigma is neither too small
// nor vastly too large) and no seed beyond 3.5 sigma.
TEST(Alignment, NoisyYawErrorIsWithinItsSigma) {
  const Scenario sc = CoastalTurn();
  const sim::VoyageCache cache(sc);
  double ss = 0.0, worst = 0.0;
  const int seeds = 12;
  for (int s = 0; s < seeds; ++s) {
    SimulationOptions so;
    so.seed = static_cast<std::uint64_t>(s);
    const Dataset d = sim::Simulate(cache, so);
    const AlignmentResult r = Align(d, Wahba(60.0));
    ASSERT_EQ(r.used, AlignmentMethod::kWahba) << r.note;
    const double z = YawError(d, r) / r.initial.sigma.att(2);
    ss += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double rms = std::sqrt(ss / seeds);
  std::printf("[figure] wahba yaw error / sigma over %d seeds: RMS %.2f, worst %.2f\n", seeds, rms,
              worst);
  EXPECT_LT(worst, 3.5);
  EXPECT_GT(rms, 0.2);  // a sigma 5 times too large would be useless
}

// Levelling on the straight cruise in waves, perfect sensors: the tilt error stays within the
// bound the uncompensated velocity change sets, and the yaw equals the course over ground up
// to the wave sway the averaging leaves (no current in the simulator, so no leeway).
TEST(Alignment, LevelCogTiltWithinTheWaveInducedBound) {
  Scenario sc = Load("coastal_cold_start");
  sc.segments.resize(1);
  sc.segments[0].duration = 70.0;
  SimulationOptions so;
  MakeNoiseFree(&sc, &so);
  const Dataset d = sim::Simulate(sc, so);
  AlignmentOptions o;
  o.method = AlignmentMethod::kLevelCog;
  const AlignmentResult r = Align(d, o);
  ASSERT_EQ(r.used, AlignmentMethod::kLevelCog);
  EXPECT_EQ(r.cog_fixes, r.fixes);
  const Eigen::Vector3d e = AttitudeError(d, r);
  std::printf("[figure] level_cog tilt error %.4f deg, bound %.4f deg, yaw error %.3f deg\n",
              e.head<2>().norm() * earth::kRadToDeg, r.level_tilt_bound * earth::kRadToDeg,
              YawError(d, r) * earth::kRadToDeg);
  EXPECT_GT(r.level_tilt_bound, 0.0);
  EXPECT_LT(e.head<2>().norm(), 1.05 * r.level_tilt_bound + 1e-5);
  EXPECT_LT(std::abs(YawError(d, r)), o.leeway_sigma);
  // The reported sigmas cover the errors.
  EXPECT_LT(std::abs(e(0)), 3.0 * r.initial.sigma.att(0));
  EXPECT_LT(std::abs(e(1)), 3.0 * r.initial.sigma.att(1));
}

// Straight cruise at constant speed in calm water: every vector is parallel to gravity, the
// heading is unobservable, and wahba says so and falls back to level_cog.
TEST(Alignment, StraightCruiseIsDegenerateAndFallsBack) {
  Scenario sc = Load("coastal_cold_start");
  sc.segments.resize(1);
  sc.segments[0].duration = 70.0;
  sc.has_waves = false;
  SimulationOptions so;
  so.seed = 3;
  const Dataset d = sim::Simulate(sc, so);
  const AlignmentResult r = Align(d, Wahba(60.0));
  EXPECT_EQ(r.requested, AlignmentMethod::kWahba);
  EXPECT_EQ(r.used, AlignmentMethod::kLevelCog);
  EXPECT_GT(r.wahba_yaw_sigma, AlignmentOptions{}.leeway_sigma);
  EXPECT_NE(r.note.find("fell back to level_cog"), std::string::npos) << r.note;
  // The fallback's yaw is the course over ground: within the leeway sigma of the truth.
  EXPECT_LT(std::abs(YawError(d, r)), r.initial.sigma.att(2));
}

TEST(Alignment, GivenKeepsTheDataSetsInitialAndApplyDropsWhatIsBefore) {
  Scenario sc = Load("paper_turn");
  const Dataset d = sim::Simulate(sc, SimulationOptions{});
  const AlignmentResult g = Align(d, AlignmentOptions{});
  EXPECT_EQ(g.used, AlignmentMethod::kGiven);
  EXPECT_EQ(g.initial.t, d.info.initial.t);
  EXPECT_TRUE(g.initial.q_nb.isApprox(d.info.initial.q_nb));
  Dataset same = d;
  const AlignmentDropped none = ApplyAlignment(g, &same);
  EXPECT_EQ(none.imu + none.gnss + none.series, 0u);

  const AlignmentResult r = Align(d, Wahba(30.0));
  Dataset a = d;
  const AlignmentDropped n = ApplyAlignment(r, &a);
  EXPECT_EQ(a.info.initial.t, r.t_end);
  EXPECT_EQ(n.imu, 3000u);  // 100 Hz rows ending at 0.01 ... 30 s
  EXPECT_EQ(n.gnss, 30u);   // fixes at 1 ... 30 s
  EXPECT_EQ(a.imu.size() + n.imu, d.imu.size());
  EXPECT_GT(a.imu.front().t, r.t_end);
  EXPECT_GT(a.gnss.front().t, r.t_end);
}

TEST(Alignment, RefusesBadOptionsAndTooFewFixes) {
  AlignmentOptions o;
  o.window = 0.0;
  EXPECT_NE(o.Validate(), "");
  o = AlignmentOptions{};
  o.leeway_sigma = -1.0;
  EXPECT_NE(o.Validate(), "");
  AlignmentMethod m;
  EXPECT_TRUE(ParseAlignmentMethod("level_cog", &m));
  EXPECT_EQ(m, AlignmentMethod::kLevelCog);
  EXPECT_FALSE(ParseAlignmentMethod("gyrocompass", &m));
  const Dataset d = sim::Simulate(Load("paper_turn"), SimulationOptions{});
  EXPECT_THROW(Align(d, Wahba(2.5)), std::invalid_argument);  // 2 fixes, position form needs 4
  AlignmentOptions lc;
  lc.method = AlignmentMethod::kLevelCog;
  lc.window = 8.0;  // at rest for the first 10 s: no course over ground
  EXPECT_THROW(Align(d, lc), std::invalid_argument);
}

}  // namespace
}  // namespace seanav
