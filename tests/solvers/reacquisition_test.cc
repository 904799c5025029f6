// The filter's re-acquisition rule (docs/estimators.md, "Re-acquisition"), on harbour data sets
// edited to make the cases: a lockout after an outage (every fix after a 30 s outage displaced
// by 40 m, as an INS that drifted that far in it sees them), the same jump in a continuing
// stream of fixes, isolated and paired outliers, and a run of outliers that disagree among
// themselves. Checked against the rule's statement: when it fires, that it
// never lets an outlier through, and that it changes nothing when it does not fire.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "seanav/core/so3.h"
#include "seanav/eval/errors.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"
#include "seanav/solvers/estimator.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using namespace seanav::sim;

const Dataset& Harbour() {
  static const Dataset d = [] {
    Scenario sc = LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/harbour.yaml");
    SimulationOptions so;
    so.seed = 4;
    return Simulate(sc, so);
  }();
  return d;
}

// Moves a fix's position by dn (m, north, east, down).
void Displace(GnssFix* f, const Eigen::Vector3d& dn) {
  const Eigen::Vector3d e =
      earth::GeodeticToEcef(f->pos) + earth::RotationEcefFromNed(f->pos.lat, f->pos.lon) * dn;
  f->pos = earth::EcefToGeodetic(e);
}

// Pointers into t: t must outlive them.
std::vector<const Innovation*> PositionInnovations(const Trajectory& t) {
  std::vector<const Innovation*> v;
  for (const Innovation& in : t.innovations)
    if (in.kind == "gnss_position") v.push_back(&in);
  return v;
}

FilterOptions NoRule() {
  FilterOptions o = EskfOptions();
  o.reacquire_after = 0;
  return o;
}

// A lockout after an outage: the fixes of the 30 s before fix `jump` withheld, and every fix
// from there on 40 m further north, as an INS that drifted that far in the outage sees them.
// Returns the index, in the edited data set, of the first displaced fix. Without the outage
// (outage false) the jump comes in a continuing stream of fixes.
std::size_t MakeLockout(Dataset* d, bool outage) {
  const std::size_t jump = 400;
  for (std::size_t k = jump; k < d->gnss.size(); ++k)
    Displace(&d->gnss[k], Eigen::Vector3d(40.0, 0.0, 0.0));
  if (!outage) return jump;
  d->gnss.erase(d->gnss.begin() + (jump - 30), d->gnss.begin() + jump);
  return jump - 30;
}

double YawDeg(const EstimateEpoch& e) {
  return so3::EulerFromMatrix(e.q_nb.toRotationMatrix()).yaw * 180.0 / M_PI;
}

TEST(Reacquisition, ALockoutEndsAtTheThirdFixAndTheFilterFollowsTheFixesAgain) {
  Dataset d = Harbour();
  const std::size_t jump = MakeLockout(&d, true);

  // Without the rule: locked out, every position fix after the jump refused.
  const Trajectory locked = RunFilter(d, NoRule());
  const auto pl = PositionInnovations(locked);
  ASSERT_EQ(pl.size(), d.gnss.size());
  std::size_t refused = 0;
  for (std::size_t k = jump; k < pl.size(); ++k) refused += pl[k]->rejected;
  EXPECT_GT(refused, (pl.size() - jump) * 9 / 10);
  EXPECT_TRUE(locked.log.empty());

  // With it (the default): the first two refused, the third re-acquires, the rest mostly pass.
  const Trajectory t = RunFilter(d, EskfOptions());
  const auto p = PositionInnovations(t);
  ASSERT_EQ(p.size(), d.gnss.size());
  for (std::size_t k = 0; k < jump; ++k) EXPECT_EQ(p[k]->reacquire_scale, 0.0);
  EXPECT_TRUE(p[jump]->rejected);
  EXPECT_TRUE(p[jump + 1]->rejected);
  EXPECT_FALSE(p[jump + 2]->rejected);
  EXPECT_GT(p[jump + 2]->reacquire_scale, 1.0);
  // The update made with the scaled covariance sees a typical innovation (NIS = dof, the
  // bisection's target).
  EXPECT_NEAR(p[jump + 2]->nis, 3.0, 1e-6);
  ASSERT_EQ(t.log.size(), 1u);
  EXPECT_NE(t.log[0].find("gnss_position re-acquired after 3 consecutive rejections after an "
                          "outage"),
            std::string::npos)
      << t.log[0];
  EXPECT_NE(t.log[0].find("position and velocity covariance scaled"), std::string::npos)
      << t.log[0];
  // The fix the INS's drift explains moves position and velocity, not the heading: the attitude
  // covariance is not scaled (its sigmas do not grow at the re-acquisition) and the heading
  // moves by less than 0.5 deg there.
  std::size_t e_re = 0;
  while (t.epochs[e_re].t < p[jump + 2]->t) ++e_re;
  const EstimateEpoch& before = t.epochs[e_re - 1];
  const EstimateEpoch& after = t.epochs[e_re];
  for (int i = kAtt; i < kAtt + 3; ++i) EXPECT_LE(after.P(i, i), before.P(i, i) * 1.01) << i;
  std::printf("[figure] the re-acquisition moved the heading by %.3f deg\n",
              YawDeg(after) - YawDeg(before));
  EXPECT_LT(std::abs(YawDeg(after) - YawDeg(before)), 0.5);
  std::size_t later_refused = 0;
  for (std::size_t k = jump + 3; k < p.size(); ++k) later_refused += p[k]->rejected;
  EXPECT_LT(later_refused, 5u);
  // 60 s after the jump the estimate is 40 m north of the truth, within a few metres.
  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  std::size_t e60 = 0;
  while (e.epochs[e60].t < p[jump]->t + SecondsToNs(60.0)) ++e60;
  const eval::EpochError& end = e.epochs.at(e60);
  EXPECT_NEAR(std::abs(end.dp_n(0)), 40.0, 3.0);
  EXPECT_LT(std::abs(end.dp_n(1)), 3.0);

  // The RTS pass takes the scaling as part of that epoch's transition: its output is finite and
  // after the jump as close to the displaced fixes.
  const Trajectory r = MakeEstimator("rts")->Run(d);
  const eval::ErrorSeries er = eval::ComputeErrors(r, d);
  EXPECT_NEAR(std::abs(er.epochs.at(e60).dp_n(0)), 40.0, 3.0);
  for (const eval::EpochError& x : er.epochs) ASSERT_TRUE(x.dp_n.allFinite());
  // The smoother's record at the re-acquisition: the filter's prediction there must still be
  // its update carried through the transition plus a positive semi-definite noise,
  // P-_{k+1} - Phi P+_k Phi^T >= 0 (scaled by P-'s diagonal, so units do not matter).
  std::vector<SmootherEpoch> rec;
  RunFilter(d, EskfOptions(), &rec);
  double q_min = 0.0;
  for (std::size_t k = 0; k + 1 < rec.size(); ++k) {
    const SmootherEpoch& a = rec[k];
    const SmootherEpoch& b = rec[k + 1];
    const ErrorCovariance Q = b.P_predicted - b.Phi * a.P_updated * b.Phi.transpose();
    const Vector15d w = b.P_predicted.diagonal().cwiseSqrt().cwiseInverse();
    const ErrorCovariance Qw = w.asDiagonal() * Q * w.asDiagonal();
    q_min =
        std::min(q_min, Eigen::SelfAdjointEigenSolver<ErrorCovariance>(0.5 * (Qw + Qw.transpose()))
                            .eigenvalues()(0));
  }
  EXPECT_GT(q_min, -1e-9);
  // Every smoothed covariance is positive definite. With the scaling taken as process noise
  // (P- scaled, the transition not) the record broke P- >= Phi P+ Phi^T (-0.45 here), and on
  // the shared drive log the backward pass gave 415 of 2184 epochs a negative variance; here
  // the old pass stayed positive definite, so the record check is the one that catches it.
  ASSERT_EQ(r.epochs.size(), t.epochs.size());
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    const ErrorCovariance& P = r.epochs[k].P;
    // Correlations, so the test does not depend on the states' units.
    const Vector15d d_inv = P.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseInverse();
    ASSERT_GT(P.diagonal().minCoeff(), 0.0) << "epoch " << k;
    const ErrorCovariance R = d_inv.asDiagonal() * P * d_inv.asDiagonal();
    const double lambda_min = Eigen::SelfAdjointEigenSolver<ErrorCovariance>(R).eigenvalues()(0);
    ASSERT_GT(lambda_min, -1e-9) << "epoch " << k << " (t = " << NsToSeconds(r.epochs[k].t)
                                 << " s)";
  }
}

// In a continuing stream of fixes a run of refusals is model mismatch, not a lockout: the rule
// waits until the run has lasted reacquire_lockout (10 s, ten fixes at 1 Hz) and then scales
// position and velocity only.
TEST(Reacquisition, InAContinuingStreamTheRuleWaitsForTheLockoutTime) {
  Dataset d = Harbour();
  const std::size_t jump = MakeLockout(&d, false);
  const Trajectory t = RunFilter(d, EskfOptions());
  const auto p = PositionInnovations(t);
  ASSERT_EQ(p.size(), d.gnss.size());
  for (std::size_t k = jump; k < jump + 10; ++k) EXPECT_TRUE(p[k]->rejected) << k - jump;
  EXPECT_FALSE(p[jump + 10]->rejected);
  EXPECT_GT(p[jump + 10]->reacquire_scale, 1.0);
  ASSERT_EQ(t.log.size(), 1u);
  EXPECT_NE(t.log[0].find("in a continuing stream"), std::string::npos) << t.log[0];
  EXPECT_NE(t.log[0].find("position and velocity covariance scaled"), std::string::npos)
      << t.log[0];
  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  EXPECT_NEAR(std::abs(e.epochs.at(jump + 60).dp_n(0)), 40.0, 3.0);
}

// The window's rule (solvers/src/smoothers/window.cc): after three refused measurements of a
// kind in a row following an outage it takes the next without the check, and its re-solve
// follows the fixes.
TEST(Reacquisition, TheWindowTakesTheFourthFixAfterThreeRefusedAndFollowsTheFixes) {
  Dataset d = Harbour();
  const std::size_t jump = MakeLockout(&d, true);
  const Trajectory t = MakeEstimator("window")->Run(d);
  const auto p = PositionInnovations(t);
  ASSERT_EQ(p.size(), d.gnss.size());
  for (std::size_t k = 0; k < jump; ++k) EXPECT_EQ(p[k]->reacquire_scale, 0.0);
  for (std::size_t k = jump; k < jump + 3; ++k) EXPECT_TRUE(p[k]->rejected) << k;
  EXPECT_FALSE(p[jump + 3]->rejected);
  // The motion into that state inflated so that the fix is typical against the prediction (NIS
  // = dof, the bisection's target), as the filter scales its covariance.
  EXPECT_GT(p[jump + 3]->reacquire_scale, 1.0);
  EXPECT_NEAR(p[jump + 3]->nis, 3.0, 1e-6);
  bool logged = false;
  for (const std::string& line : t.log)
    logged |= line.find("window took a gnss_position measurement") != std::string::npos;
  EXPECT_TRUE(logged);
  const eval::ErrorSeries e = eval::ComputeErrors(t, d);
  int taken = 0;
  for (std::size_t k = jump; k < p.size(); ++k) taken += p[k]->reacquire_scale > 0.0;
  // Epochs (fixes) 10, 60 and 200 s after the jump.
  const auto at = [&](double dt) -> const eval::EpochError& {
    std::size_t i = 0;
    while (e.epochs[i].t < p[jump]->t + SecondsToNs(dt)) ++i;
    return e.epochs.at(i);
  };
  for (double dt : {10.0, 30.0, 60.0, 120.0, 200.0})
    std::printf("[figure] window %.0f s after a 40 m jump: %.2f m north; %d re-acquisitions\n", dt,
                at(dt).dp_n(0), taken);
  // The window follows at once: the inflated motion lets the state jump there, and the fixes
  // before the jump leave the window within its 10 s.
  EXPECT_EQ(taken, 1);
  EXPECT_NEAR(std::abs(at(10.0).dp_n(0)), 40.0, 2.0);
  EXPECT_NEAR(std::abs(at(60.0).dp_n(0)), 40.0, 2.0);
  EXPECT_NEAR(std::abs(at(200.0).dp_n(0)), 40.0, 2.0);
  EXPECT_LT(std::abs(at(200.0).dp_n(1)), 3.0);
  for (const eval::EpochError& x : e.epochs) ASSERT_TRUE(x.dp_n.allFinite());
  // Without the outage the window waits ten refused fixes (reacquire_lockout) as the filter.
  Dataset c = Harbour();
  const std::size_t jc = MakeLockout(&c, false);
  const Trajectory tc = MakeEstimator("window")->Run(c);  // kept: pc points into it
  const auto pc = PositionInnovations(tc);
  for (std::size_t k = jc; k < jc + 10; ++k) EXPECT_TRUE(pc[k]->rejected) << k - jc;
  EXPECT_FALSE(pc[jc + 10]->rejected);
}

TEST(Reacquisition, NoOutlierGetsThroughAndWhenTheRuleDoesNotFireNothingChanges) {
  Dataset d = Harbour();
  test::Random rng(11);
  // 3% isolated outliers of 30-100 m and of 5-15 m in random directions, two pairs and a run of
  // three in a row that point different ways.
  std::set<std::size_t> outliers, large;
  auto corrupt = [&](std::size_t k, double lo, double hi) {
    Displace(&d.gnss[k], rng.Uniform(lo, hi) * rng.UnitVec3());
    outliers.insert(k);
    if (lo >= 30.0) large.insert(k);
  };
  for (std::size_t k = 30; k + 30 < d.gnss.size(); k += 33) corrupt(k, 30.0, 100.0);
  for (std::size_t k = 45; k + 30 < d.gnss.size(); k += 97) corrupt(k, 5.0, 15.0);
  for (const std::size_t k : {200u, 201u, 500u, 501u}) corrupt(k, 30.0, 100.0);
  corrupt(700, 30.0, 60.0);
  Displace(&d.gnss[701], Eigen::Vector3d(0.0, -45.0, 0.0));
  Displace(&d.gnss[702], Eigen::Vector3d(50.0, 30.0, 0.0));
  for (const std::size_t k : {701u, 702u}) {
    outliers.insert(k);
    large.insert(k);
  }

  const Trajectory with = RunFilter(d, EskfOptions());
  const Trajectory without = RunFilter(d, NoRule());
  EXPECT_TRUE(with.log.empty()) << with.log.front();
  const auto pw = PositionInnovations(with), po = PositionInnovations(without);
  ASSERT_EQ(pw.size(), d.gnss.size());
  std::size_t accepted_large = 0, accepted_with = 0, accepted_without = 0;
  for (const std::size_t k : outliers) {
    accepted_with += !pw[k]->rejected;
    accepted_without += !po[k]->rejected;
  }
  for (const std::size_t k : large) accepted_large += !pw[k]->rejected;
  EXPECT_EQ(accepted_large, 0u);
  EXPECT_EQ(accepted_with, accepted_without);
  // Not fired: the same estimates to the bit.
  ASSERT_EQ(with.epochs.size(), without.epochs.size());
  for (std::size_t k = 0; k < with.epochs.size(); ++k) {
    ASSERT_EQ(with.epochs[k].pos.lat, without.epochs[k].pos.lat) << k;
    ASSERT_EQ(with.epochs[k].pos.lon, without.epochs[k].pos.lon) << k;
    ASSERT_EQ(with.epochs[k].pos.h, without.epochs[k].pos.h) << k;
    ASSERT_EQ(with.epochs[k].P, without.epochs[k].P) << k;
  }
}

TEST(Reacquisition, OptionsAreChecked) {
  FilterOptions o = EskfOptions();
  o.reacquire_after = 2;  // a run of two has no dof to test: two outliers in a row would pass
  EXPECT_NE(o.Validate().find("reacquire_after"), std::string::npos);
  o.reacquire_after = 0;
  EXPECT_EQ(o.Validate(), "");
  o.reacquire_after = 3;
  o.reacquire_probability = 1.0;
  EXPECT_NE(o.Validate().find("reacquire_probability"), std::string::npos);
  EXPECT_EQ(PaperEkfOptions().reacquire_after, 0);  // the paper's filter has no such rule
}

}  // namespace
}  // namespace seanav
