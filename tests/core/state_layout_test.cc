// StateLayout: the fixed order of the calibration blocks whatever order they are asked in,
// lookups by name with errors that list what there is, the Gauss-Markov discretization against
// the closed form and a Monte-Carlo run of it, the priors from the unmodelled errors, and the
// honest noise left once blocks are estimated.
#include "seanav/core/state_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "seanav/core/error_state.h"

namespace seanav {
namespace {

TEST(StateLayout, TheNavigationStateIsCoresFifteen) {
  const StateLayout s;
  EXPECT_EQ(s.dim(), kErrorStateDim);
  EXPECT_EQ(s.Offset("position"), kPos);
  EXPECT_EQ(s.Offset("velocity"), kVel);
  EXPECT_EQ(s.Offset("attitude"), kAtt);
  EXPECT_EQ(s.Offset("gyro_bias"), kBg);
  EXPECT_EQ(s.Offset("accel_bias"), kBa);
  EXPECT_TRUE(s.CalibrationNames().empty());
  EXPECT_EQ(s, StateLayout(std::vector<std::string>{}));
}

TEST(StateLayout, CalibrationBlocksFollowInTheOneOrderWhateverOrderTheyAreAskedIn) {
  const StateLayout a({"time_offset", "lever_arm", "gyro_scale"});
  const StateLayout b({"gyro_scale", "time_offset", "lever_arm"});
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.dim(), 15 + 3 + 3 + 1);
  EXPECT_EQ(a.Offset("gyro_scale"), 15);
  EXPECT_EQ(a.Offset("lever_arm"), 18);
  EXPECT_EQ(a.Offset("time_offset"), 21);
  EXPECT_EQ(a.Size("time_offset"), 1);
  EXPECT_EQ(a.CalibrationNames(),
            (std::vector<std::string>{"gyro_scale", "lever_arm", "time_offset"}));
  EXPECT_EQ(a.Describe(),
            "position 0-2, velocity 3-5, attitude 6-8, gyro_bias 9-11, accel_bias 12-14, "
            "gyro_scale 15-17, lever_arm 18-20, time_offset 21");
  EXPECT_NE(a, StateLayout({"gyro_scale", "lever_arm"}));
  // Every block at once: the sizes of the table in docs/conventions.md.
  std::vector<std::string> all;
  for (const CalibrationBlockInfo& i : CalibrationBlocks()) all.push_back(i.name);
  const StateLayout full(all);
  EXPECT_EQ(full.dim(), 15 + 3 + 3 + 6 + 6 + 9 + 3 + 1);
  int expected = 15;
  for (const CalibrationBlockInfo& i : CalibrationBlocks()) {
    EXPECT_EQ(full.Offset(i.name), expected) << i.name;
    expected += i.size;
  }
}

TEST(StateLayout, UnknownAndRepeatedBlocksAreRefusedWithWhatThereIs) {
  try {
    StateLayout({"lever_arm", "gyro_scales"});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'gyro_scales' is not a calibration block"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gyro_g_sensitivity"), std::string::npos);
  }
  EXPECT_THROW(StateLayout({"lever_arm", "lever_arm"}), std::invalid_argument);
  const StateLayout s({"lever_arm"});
  try {
    s.Offset("time_offset");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("no block 'time_offset' in this state"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("lever_arm"), std::string::npos);
  }
  EXPECT_FALSE(s.Has("time_offset"));
  EXPECT_TRUE(s.Has("lever_arm"));
  EXPECT_TRUE(s.Has("attitude"));
}

TEST(CalibrationProcess, ConstantAndGaussMarkovDiscretization) {
  double phi = 0.0, q = -1.0;
  CalibrationProcess constant;
  EXPECT_TRUE(constant.IsConstant());
  EXPECT_TRUE(constant.Validate().empty());
  constant.Discretize(10.0, 0.5, &phi, &q);
  EXPECT_EQ(phi, 1.0);
  EXPECT_EQ(q, 0.0);
  CalibrationProcess gm{100.0};
  EXPECT_FALSE(gm.IsConstant());
  gm.Discretize(1.0, 0.5, &phi, &q);
  EXPECT_DOUBLE_EQ(phi, std::exp(-0.01));
  EXPECT_NEAR(q, 0.25 * (1.0 - std::exp(-0.02)), 1e-16);
  // At dt << tau: the continuous form's q = 2 sigma^2 dt / tau, without cancellation.
  gm.Discretize(1e-9, 0.5, &phi, &q);
  EXPECT_NEAR(q / (2.0 * 0.25 * 1e-9 / 100.0), 1.0, 1e-8);
  EXPECT_FALSE(CalibrationProcess{0.0}.Validate().empty());
  EXPECT_FALSE(CalibrationProcess{-3.0}.Validate().empty());
  EXPECT_FALSE(CalibrationProcess{std::nan("")}.Validate().empty());
}

TEST(CalibrationProcess, AGaussMarkovRunKeepsItsSteadyStateSigmaAndCorrelation) {
  // 20,000 independent runs of 300 steps of 1 s, tau = 60 s, sigma = 2, from the steady state:
  // the variance stays sigma^2 and the correlation over 60 s is exp(-1). Standard errors: of a
  // variance, sigma^2 sqrt(2 / n) = 0.040; of the correlation, about 0.006.
  const CalibrationProcess gm{60.0};
  const double sigma = 2.0;
  double phi = 0.0, q = 0.0;
  gm.Discretize(1.0, sigma, &phi, &q);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  const int runs = 20000;
  double sum_end2 = 0.0, sum_cross = 0.0, sum_60_2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    double x = sigma * n01(rng);
    double x_at_240 = 0.0;
    for (int k = 1; k <= 300; ++k) {
      x = phi * x + std::sqrt(q) * n01(rng);
      if (k == 240) x_at_240 = x;
    }
    sum_end2 += x * x;
    sum_cross += x * x_at_240;
    sum_60_2 += x_at_240 * x_at_240;
  }
  EXPECT_NEAR(sum_end2 / runs, sigma * sigma, 4 * 0.040 * 1.0);
  EXPECT_NEAR(sum_cross / std::sqrt(sum_end2 * sum_60_2), std::exp(-1.0), 4 * 0.006);
}

TEST(CalibrationPrior, FromTheUnmodelledErrorsAndTheHonestNoiseLeftOver) {
  ImuUnmodelledErrors u;
  u.gyro_scale = 1e-3;
  u.accel_scale = 2e-3;
  u.gyro_misalignment = 5e-4;
  u.accel_misalignment = 6e-4;
  u.gyro_g_sensitivity = 1e-5;
  u.accel_vertical_coupling = 1e-4;
  u.gyro_bias_instability = 1e-6;
  EXPECT_EQ(CalibrationPriorSigma("gyro_scale", u), std::vector<double>(3, 1e-3));
  EXPECT_EQ(CalibrationPriorSigma("accel_misalignment", u), std::vector<double>(6, 6e-4));
  EXPECT_EQ(CalibrationPriorSigma("gyro_g_sensitivity", u), std::vector<double>(9, 1e-5));
  EXPECT_TRUE(CalibrationPriorSigma("lever_arm", u).empty());
  EXPECT_TRUE(CalibrationPriorSigma("time_offset", u).empty());
  EXPECT_TRUE(CalibrationPriorSigma("gyro_scale", ImuUnmodelledErrors{}).empty());
  EXPECT_THROW(CalibrationPriorSigma("compass", u), std::invalid_argument);

  const ImuUnmodelledErrors left =
      WithoutEstimated(u, StateLayout({"gyro_scale", "accel_misalignment", "lever_arm"}));
  EXPECT_EQ(left.gyro_scale, 0.0);
  EXPECT_EQ(left.accel_misalignment, 0.0);
  EXPECT_EQ(left.accel_scale, 2e-3);
  EXPECT_EQ(left.gyro_misalignment, 5e-4);
  EXPECT_EQ(left.gyro_g_sensitivity, 1e-5);
  EXPECT_EQ(left.accel_vertical_coupling, 1e-4);
  EXPECT_EQ(left.gyro_bias_instability, 1e-6);
  // Nothing estimated: nothing removed.
  const ImuUnmodelledErrors same = WithoutEstimated(u, StateLayout());
  EXPECT_EQ(same.gyro_scale, u.gyro_scale);
  EXPECT_EQ(same.gyro_g_sensitivity, u.gyro_g_sensitivity);
}

}  // namespace
}  // namespace seanav
