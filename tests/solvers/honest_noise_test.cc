// Honest noise (docs/estimators.md, "Honest noise"): the data set's unmodelled IMU errors as
// process noise and bias prior, and correlated GNSS errors weighted by their information. Checked
// against the stated formulas on motions where they have a closed form (a level yaw at constant
// rate, a heave), and for what must not change: a model-matched data set, the gate's covariance.
#include <gtest/gtest.h>

#include <cmath>

#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"

namespace seanav {
namespace {

using namespace seanav::sim;

// A filter with no base noise at all, level and at rest in flat-Earth NED, with only the given
// unmodelled errors; propagates 1 s of 100 Hz increments of body rate w and kinematic
// acceleration a (specific force a - g) and returns the covariance.
ErrorCovariance Propagated(const ImuUnmodelledErrors& u, const Eigen::Vector3d& w,
                           const Eigen::Vector3d& a) {
  FilterOptions o = EskfOptions();
  o.noise_from_dataset = false;
  o.unmodelled = u;
  o.covariance_interval = 0.0;  // per step: the rates are constant anyway
  EarthModelOptions earth;
  earth.flat_earth = true;
  earth.flat_gravity = 9.8;
  NominalState x0;
  ErrorStateFilter f(o, earth, x0, ErrorCovariance::Zero());
  const Eigen::Vector3d g(0.0, 0.0, 9.8);
  for (int k = 0; k < 100; ++k) {
    ImuIncrement inc;
    inc.dt = SecondsToNs(0.01);
    inc.dtheta = w * 0.01;
    // Specific force in b; the attitude turns only about down, which leaves gravity along z.
    const Eigen::Matrix3d C_bn = f.state().nav.q_nb.toRotationMatrix().transpose();
    inc.dv = (C_bn * a - C_bn * g) * 0.01;
    f.Propagate(inc);
  }
  f.FlushCovariance();
  return f.P();
}

TEST(HonestNoise, GyroScaleFactorInAYawGivesItsStatedVarianceRateOnTheDownAxisOnly) {
  ImuUnmodelledErrors u;
  u.gyro_scale = 500e-6;
  const double w = 0.05;  // rad/s about down
  const ErrorCovariance P = Propagated(u, Eigen::Vector3d(0, 0, w), Eigen::Vector3d::Zero());
  // White noise of variance (s w)^2 times the correlation time (10 s), over 1 s.
  const double expected = u.gyro_scale * u.gyro_scale * w * w * 10.0 * 1.0;
  EXPECT_NEAR(P(kAtt + 2, kAtt + 2), expected, 1e-6 * expected);
  EXPECT_LT(std::abs(P(kAtt, kAtt)), 1e-12 * expected);
  EXPECT_LT(std::abs(P(kAtt + 1, kAtt + 1)), 1e-12 * expected);
  // A misalignment instead puts the same rate on the two other axes.
  ImuUnmodelledErrors m;
  m.gyro_misalignment = 1e-3;
  const ErrorCovariance Pm = Propagated(m, Eigen::Vector3d(0, 0, w), Eigen::Vector3d::Zero());
  const double em = m.gyro_misalignment * m.gyro_misalignment * w * w * 10.0;
  EXPECT_NEAR(Pm(kAtt, kAtt), em, 1e-3 * em);
  EXPECT_NEAR(Pm(kAtt + 1, kAtt + 1), em, 1e-3 * em);
  EXPECT_LT(std::abs(Pm(kAtt + 2, kAtt + 2)), 1e-9 * em);
}

TEST(HonestNoise, AHeaveExcitesTheVerticalCouplingAndScaleButGravityAloneDoesNot) {
  ImuUnmodelledErrors u;
  u.accel_scale = 1e-3;
  u.accel_vertical_coupling = 2e-3;
  // At rest: gravity's part is the bias prior's, not process noise.
  const ErrorCovariance P0 = Propagated(u, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LT((P0.block<3, 3>(kVel, kVel).norm()), 1e-18);
  // A heave acceleration of 1 m/s^2 (up: -1 down): scale on z, coupling on x and y.
  const ErrorCovariance P = Propagated(u, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1.0));
  EXPECT_NEAR(P(kVel + 2, kVel + 2), 1e-6 * 10.0, 1e-9);
  EXPECT_NEAR(P(kVel, kVel), 4e-6 * 10.0, 1e-9);
  EXPECT_NEAR(P(kVel + 1, kVel + 1), 4e-6 * 10.0, 1e-9);
}

class HonestNoiseOnData : public ::testing::Test {
 protected:
  static const Dataset& Matched() {
    static const Dataset d = [] {
      Scenario sc =
          LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/paper_turn.yaml");
      return Simulate(sc, SimulationOptions{});
    }();
    return d;
  }
};

TEST_F(HonestNoiseOnData, TheBiasPriorWidensByGravitysPartAndMatchedDataIsUntouched) {
  Dataset d = Matched();
  FilterOptions off = EskfOptions();
  off.unmodelled_noise = false;
  const Trajectory a = RunFilter(d, EskfOptions()), b = RunFilter(d, off);
  ASSERT_EQ(a.epochs.size(), b.epochs.size());
  for (std::size_t k = 0; k < a.epochs.size(); ++k) ASSERT_EQ(a.epochs[k].P, b.epochs[k].P) << k;
  d.info.imu_unmodelled.gyro_g_sensitivity = 1e-5;
  d.info.imu_unmodelled.accel_misalignment = 1e-3;
  d.info.imu_unmodelled.accel_scale = 2e-3;
  const Trajectory c = RunFilter(d, EskfOptions());
  const double g = std::abs(d.info.earth.flat_gravity);
  const ErrorCovariance dP = c.epochs[0].P - a.epochs[0].P;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dP(kBg + i, kBg + i), 1e-10 * g * g, 1e-22);
  EXPECT_NEAR(dP(kBa, kBa), 1e-6 * g * g, 1e-15);
  EXPECT_NEAR(dP(kBa + 2, kBa + 2), 4e-6 * g * g, 1e-15);
  // The paper's filter ignores them.
  const Trajectory p = RunFilter(d, PaperEkfOptions()), q = RunFilter(Matched(), PaperEkfOptions());
  ASSERT_EQ(p.epochs.back().P, q.epochs.back().P);
}

TEST_F(HonestNoiseOnData, ACorrelatedGnssErrorKeepsTheGateButGivesLessInformation) {
  const Dataset& d = Matched();
  Dataset c = d;
  c.info.gnss.correlated_sigma_pos = Eigen::Vector3d(1.0, 1.0, 1.0);
  c.info.gnss.correlated_tau_pos = 60.0;  // k = 2 tau rate = 120
  const Trajectory a = RunFilter(d, EskfOptions()), b = RunFilter(c, EskfOptions());
  ASSERT_FALSE(b.innovations.empty());
  // The first update's S (the gate's) is the same: same prior, same fix covariance.
  EXPECT_EQ(a.innovations[0].S, b.innovations[0].S);
  // After it, less was learnt: the horizontal position variance is larger.
  EXPECT_GT(b.epochs[1].P(kPos, kPos), 1.2 * a.epochs[1].P(kPos, kPos));
  // With 2 tau rate = 1 the correlated error is white at the fix rate: nothing changes.
  c.info.gnss.correlated_tau_pos = 0.5;
  const Trajectory w = RunFilter(c, EskfOptions());
  ASSERT_EQ(w.epochs.size(), a.epochs.size());
  for (std::size_t k = 0; k < a.epochs.size(); ++k) ASSERT_EQ(w.epochs[k].P, a.epochs[k].P) << k;
}

}  // namespace
}  // namespace seanav
