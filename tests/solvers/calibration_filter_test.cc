// The filter with calibration states (FilterOptions::calibration): its accumulated transition over
// every column of the augmented state against central differences of the mechanization driven by
// the corrected rows, on a turning, accelerating body; no information on what the data cannot
// tell apart (a closed form); and its calibration estimates against the simulator's drawn terms
// in the calibration model (fixed seed).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "seanav/core/imu_calibration.h"
#include "seanav/core/so3.h"
#include "seanav/sim/provenance.h"
#include "seanav/sim/simulate.h"
#include "seanav/solvers/eskf.h"
#include "seanav_test/numerical.h"

namespace seanav {
namespace {

using VecX = Eigen::VectorXd;

const std::vector<std::string> kImuBlocks = {"gyro_scale", "accel_scale", "gyro_misalignment",
                                             "accel_misalignment", "gyro_g_sensitivity"};

// The conventions' retraction and its inverse (docs/conventions.md), written here independently
// of the solvers' own; the calibration elements are Euclidean.
struct Aug {
  NominalState x;
  VecX c;
};
Aug Plus(const EarthModel& earth, const Aug& a, const VecX& d) {
  Aug y = a;
  y.x.nav.pos_llh_or_ned = earth.Displace(a.x.nav.pos_llh_or_ned, d.segment<3>(kPos));
  y.x.nav.v_n += d.segment<3>(kVel);
  y.x.nav.q_nb = so3::ExpQuat(Eigen::Vector3d(d.segment<3>(kAtt))) * a.x.nav.q_nb;
  y.x.b_g += d.segment<3>(kBg);
  y.x.b_a += d.segment<3>(kBa);
  y.c += d.tail(d.size() - 15);
  return y;
}
VecX Minus(const EarthModel& earth, const Aug& a, const Aug& b) {
  VecX d(15 + a.c.size());
  d.segment<3>(kPos) = earth.Difference(a.x.nav.pos_llh_or_ned, b.x.nav.pos_llh_or_ned);
  d.segment<3>(kVel) = a.x.nav.v_n - b.x.nav.v_n;
  d.segment<3>(kAtt) = so3::Log(Eigen::Matrix3d(a.x.nav.q_nb.toRotationMatrix() *
                                                b.x.nav.q_nb.toRotationMatrix().transpose()));
  d.segment<3>(kBg) = a.x.b_g - b.x.b_g;
  d.segment<3>(kBa) = a.x.b_a - b.x.b_a;
  d.tail(a.c.size()) = a.c - b.c;
  return d;
}

// The raw row k of a body that turns about all axes at varying rates and accelerates, measured
// by an IMU with biases b and calibration c (the model's forward form: the test inverts it
// through CorrectImuIncrement, which core's test checks against that form).
ImuIncrement Row(int k, TimeNs dt) {
  const double t = k * NsToSeconds(dt);
  ImuIncrement inc;
  inc.dt = dt;
  const Eigen::Vector3d w(0.2 * std::sin(2.0 * t), -0.1 + 0.15 * std::cos(3.0 * t), 0.4);
  const Eigen::Vector3d f(0.8 * std::cos(t), -0.5 + 0.3 * std::sin(4.0 * t), -9.7);
  inc.dtheta = w * NsToSeconds(dt);
  inc.dv = f * NsToSeconds(dt);
  return inc;
}

// The state reached from `a` (its biases and calibration the true ones) over n rows.
Aug PropagateTrue(const MechanizationOptions& mo, const StateLayout& layout, const Aug& a, int n,
                  TimeNs dt) {
  Strapdown ins(mo, a.x.nav);
  const ImuCalibration cal = ImuCalibrationFrom(layout, a.c);
  ImuBias b;
  b.gyro = a.x.b_g;
  b.accel = a.x.b_a;
  for (int k = 0; k < n; ++k) {
    const ImuIncrement raw = Row(k, dt);
    ImuIncrement c = raw;
    CorrectImuIncrement(cal, b, NsToSeconds(dt), raw.dtheta, raw.dv, &c.dtheta, &c.dv);
    ins.Step(c);
  }
  Aug y = a;
  y.x.nav = ins.state();
  return y;
}

class CalibrationTransition : public ::testing::TestWithParam<bool> {};

TEST_P(CalibrationTransition, MatchesFiniteDifferencesInEveryColumn) {
  const bool flat = GetParam();
  EarthModelOptions eo;
  eo.flat_earth = flat;
  eo.origin = {50 * earth::kDegToRad, 3 * earth::kDegToRad, 0.0};
  MechanizationOptions mo;
  mo.earth = eo;
  const EarthModel earth(eo);
  const StateLayout layout(kImuBlocks);
  const int n_state = layout.dim();
  Aug a;
  a.x.nav.pos_llh_or_ned = earth.FromGeodetic({50 * earth::kDegToRad, 3 * earth::kDegToRad, 20.0});
  a.x.nav.v_n = Eigen::Vector3d(8.0, 3.0, 0.2);
  a.x.nav.q_nb = so3::ExpQuat(Eigen::Vector3d(0.05, -0.03, 1.2));
  a.x.b_g = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  a.x.b_a = Eigen::Vector3d(0.01, -0.02, 0.015);
  a.c = VecX(n_state - 15);
  for (Eigen::Index i = 0; i < a.c.size(); ++i) a.c(i) = 0.005 * std::cos(1.3 * double(i));
  const TimeNs dt = 10'000'000;
  const int n = 100;

  FilterOptions fo;
  fo.covariance_interval = 0.0;
  fo.record_for_smoother = true;
  fo.noise_from_dataset = false;
  fo.calibration = kImuBlocks;
  ErrorStateFilter f(fo, eo, a.x, Eigen::MatrixXd::Identity(n_state, n_state),
                     VecX::Ones(n_state - 15));
  f.SetCalibration(a.c);
  for (int k = 0; k < n; ++k) f.Propagate(Row(k, dt));
  const Eigen::MatrixXd Phi = f.transition();
  ASSERT_EQ(Phi.rows(), n_state);
  const Aug a1 = PropagateTrue(mo, layout, a, n, dt);
  // The nominal state the filter reached is the true propagation of its estimates.
  EXPECT_LT(Minus(earth, a1, Aug{f.state(), f.calibration()}).norm(), 1e-9);
  Eigen::MatrixXd Num(n_state, n_state);
  for (int i = 0; i < n_state; ++i) {
    // Steps as eskf_test's: large enough that the position change (>= 1e-4 m here) dwarfs the
    // 1.4e-9 m resolution of a latitude in rad (at 1e-5 the differences were 1e-4 off in
    // WGS-84), small enough that the third-order terms stay below the tolerance.
    const double h = i < 15 ? std::array<double, 5>{0.1, 1e-2, 1e-4, 1e-5, 1e-3}[i / 3] : 1e-3;
    VecX d = VecX::Zero(n_state);
    d(i) = h;
    const VecX ep = Minus(earth, PropagateTrue(mo, layout, Plus(earth, a, d), n, dt), a1);
    d(i) = -h;
    const VecX em = Minus(earth, PropagateTrue(mo, layout, Plus(earth, a, d), n, dt), a1);
    Num.col(i) = (ep - em) / (2 * h);
  }
  // As eskf_test: terms of order v/R neglected and the per-sample discretization (the rows'
  // rates change by up to 1% from one row to the next here).
  for (int i = 0; i < n_state; ++i)
    EXPECT_TRUE(
        test::MatricesNear(Eigen::MatrixXd(Phi.col(i)), Eigen::MatrixXd(Num.col(i)), 5e-5, 5e-5))
        << (flat ? "flat" : "wgs84") << ", column " << i << " ("
        << (i < 15 ? "navigation" : "calibration") << ")\nfilter:\n"
        << Phi.col(i).transpose() << "\nnumerical:\n"
        << Num.col(i).transpose();
}
INSTANTIATE_TEST_SUITE_P(Eskf, CalibrationTransition, ::testing::Values(false, true));

// On calm water f_b is -g on z throughout, so a gyro g-sensitivity S_xz acts as a gyro bias
// b_gx - g S_xz: only that sum is observable, and what separates S_xz from b_gx is the priors
// alone, the turn-on bias' (sigma_b, drawn once) and S's (sigma_S). The random walk of the bias
// adds nothing on S. Closed form: var(S_xz | everything) = 1 / (1 / sigma_S^2 + g^2 / sigma_b^2).
// Without the rate Jacobian in the updates' H (a lever-arm velocity sees b_g but, with zero
// calibration columns, not S), the sigma fell to a third of this and the errors reached 5
// sigma.
TEST(CalibrationFilter, GainsNoInformationTheDataCannotGive) {
  sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/coastal.yaml");
  sc.has_waves = false;
  sim::SimulationOptions so;
  so.imu_grade = "consumer";
  so.model = "calibration";
  so.seed = 1;
  const Dataset d = sim::Simulate(sc, so);
  FilterOptions fo = EskfOptions();
  fo.calibration = {"gyro_g_sensitivity"};
  const Trajectory t = RunFilter(d, fo);
  ASSERT_EQ(t.layout.dim(), 24);
  const EstimateEpoch& last = t.epochs.back();
  const double sigma_S = d.info.imu_unmodelled.gyro_g_sensitivity;
  const double sigma_b = d.info.imu_noise.gyro_bias_sigma, g = 9.8;
  const double bound = 1.0 / std::sqrt(1.0 / (sigma_S * sigma_S) + g * g / (sigma_b * sigma_b));
  for (int row = 0; row < 2; ++row) {  // S_xz, S_yz: elements 2 and 5 of the block
    const int k = 3 * row + 2;
    const double sigma = std::sqrt(last.calibration_P(k, k));
    EXPECT_GT(sigma, 0.95 * bound) << "S row " << row << ": the filter claims information";
    EXPECT_LT(sigma, 1.05 * bound) << "S row " << row;
  }
}

// The calibration model of the simulator (`--model calibration`) is the filter's: each
// element's error over its sigma at the end of a consumer-grade coastal voyage (fixed seed) is
// a draw of N(0, 1). Across 10 seeds (docs/estimators.md) the RMS per block was 0.88-1.17; here
// one seed's 27 elements must have an RMS under 1.5 and none beyond 4.
TEST(CalibrationFilter, RecoversTheSimulatorsDrawnTerms) {
  const sim::Scenario sc =
      sim::LoadScenario(std::string(SEANAV_SOURCE_DIR) + "/data/scenarios/coastal.yaml");
  sim::SimulationOptions so;
  so.imu_grade = "industrial";
  so.model = "calibration";
  so.seed = 2;
  const Dataset d = sim::Simulate(sc, so);
  FilterOptions fo = EskfOptions();
  fo.calibration = kImuBlocks;
  const Trajectory t = RunFilter(d, fo);
  const EstimateEpoch& last = t.epochs.back();
  const VecX truth = sim::DrawnCalibration(sim::ReadProvenance(d.info).drawn, t.layout);
  ASSERT_EQ(truth.size(), last.calibration.size());
  double sum = 0.0, worst = 0.0;
  for (Eigen::Index k = 0; k < truth.size(); ++k) {
    const double z = (truth(k) - last.calibration(k)) / std::sqrt(last.calibration_P(k, k));
    sum += z * z;
    worst = std::max(worst, std::abs(z));
  }
  const double rms = std::sqrt(sum / double(truth.size()));
  EXPECT_LT(rms, 1.5);
  EXPECT_GT(rms, 0.5);  // sigmas not inflated either
  EXPECT_LT(worst, 4.0);
}

TEST(CalibrationFilter, ChecksSizesAndNames) {
  EarthModelOptions eo;
  eo.flat_earth = true;
  FilterOptions fo;
  fo.noise_from_dataset = false;
  fo.calibration = {"gyro_scale"};
  NominalState x;
  EXPECT_THROW(ErrorStateFilter(fo, eo, x, Eigen::MatrixXd::Identity(15, 15), VecX::Ones(3)),
               std::invalid_argument);
  EXPECT_THROW(ErrorStateFilter(fo, eo, x, Eigen::MatrixXd::Identity(18, 18), VecX::Ones(2)),
               std::invalid_argument);
  ErrorStateFilter ok(fo, eo, x, Eigen::MatrixXd::Identity(18, 18), VecX::Ones(3));
  EXPECT_EQ(ok.layout().Offset("gyro_scale"), 15);
  EXPECT_EQ(ok.calibration(), VecX::Zero(3));
  EXPECT_THROW(ok.SetCalibration(VecX::Zero(2)), std::invalid_argument);
  // The option's text: ',' or '+' between names, "imu" for the five IMU blocks.
  {
    FilterOptions o;
    OptionTable table;
    BindFilterOptions(&o, &table);
    table.Set("calibration", "imu");
    EXPECT_EQ(o.calibration, kImuBlocks);
    table.Set("calibration", "gyro_scale+accel_scale");
    EXPECT_EQ(o.calibration, (std::vector<std::string>{"gyro_scale", "accel_scale"}));
    table.Set("calibration", "");
    EXPECT_TRUE(o.calibration.empty());
    EXPECT_THROW(table.Set("calibration", "gyro_scale,gyro_scale"), std::invalid_argument);
    EXPECT_THROW(table.Set("calibration_tau", "0"), std::invalid_argument);
    table.Set("calibration_tau", "inf");
    EXPECT_TRUE(std::isinf(o.calibration_tau));
  }
  fo.calibration = {"gyro_scales"};
  EXPECT_NE(fo.Validate().find("not a calibration block"), std::string::npos) << fo.Validate();
  fo.calibration = {"lever_arm", "time_offset"};
  EXPECT_EQ(fo.Validate(), "");
  // Their priors are options (no data set records them); 0 is not a prior.
  {
    CommonOptions co;
    co.calibration = {"lever_arm", "time_offset"};
    const Eigen::VectorXd sigma = CalibrationPrior(LayoutOf(co), {}, co);
    ASSERT_EQ(sigma.size(), 4);
    EXPECT_EQ(sigma(0), co.calibration_prior_lever_arm);
    EXPECT_EQ(sigma(3), co.calibration_prior_time_offset);
    OptionTable table;
    BindCommonOptions(&co, &table);
    EXPECT_THROW(table.Set("calibration_prior_time_offset", "0"), std::invalid_argument);
    table.Set("calibration_prior_lever_arm", "0.05");
    EXPECT_EQ(co.calibration_prior_lever_arm, 0.05);
  }
}

}  // namespace
}  // namespace seanav
