// Shared helpers of the factor tests: a state as Ceres parameter blocks, random states, and a
// short noise-free IMU record on a closed-form turning, heaving motion in ECEF.
#pragma once

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/preintegration.h"
#include "seanav/core/so3.h"
#include "seanav_test/numerical.h"

namespace seanav::factors::test_util {

/// GradientChecker::Probe as a gtest assertion. ProbeResults holds Eigen matrices allocated
/// inside libceres; under AddressSanitizer (the sanitize preset) Eigen stops trusting malloc's
/// alignment and frees them with its own scheme, which does not match the (uninstrumented)
/// library's. So probe without results, and fetch them only to report a failure.
inline ::testing::AssertionResult ProbeOk(const ceres::GradientChecker& checker,
                                          double const* const* parameters, double precision) {
  if (checker.Probe(parameters, precision, nullptr)) return ::testing::AssertionSuccess();
  ceres::GradientChecker::ProbeResults res;
  checker.Probe(parameters, precision, &res);
  return ::testing::AssertionFailure() << res.error_log;
}

/// One state's five parameter blocks: r_e, q_eb (x y z w), v_e, b_g, b_a.
struct StateBlocks {
  std::array<double, 3> r, v, bg, ba;
  std::array<double, 4> q;
  explicit StateBlocks(const ImuState& s) {
    Eigen::Map<Eigen::Vector3d>(r.data()) = s.p_w;
    Eigen::Map<Eigen::Vector4d>(q.data()) = s.q_wb.coeffs();
    Eigen::Map<Eigen::Vector3d>(v.data()) = s.v_w;
    Eigen::Map<Eigen::Vector3d>(bg.data()) = s.bias.gyro;
    Eigen::Map<Eigen::Vector3d>(ba.data()) = s.bias.accel;
  }
  ImuState State() const {
    ImuState s;
    s.p_w = Eigen::Map<const Eigen::Vector3d>(r.data());
    s.q_wb = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(q.data()));
    s.v_w = Eigen::Map<const Eigen::Vector3d>(v.data());
    s.bias.gyro = Eigen::Map<const Eigen::Vector3d>(bg.data());
    s.bias.accel = Eigen::Map<const Eigen::Vector3d>(ba.data());
    return s;
  }
  std::vector<double*> Pointers() { return {r.data(), q.data(), v.data(), bg.data(), ba.data()}; }
};

/// A state near the Earth's surface at a random place, attitude, velocity and bias.
inline ImuState RandomState(test::Random* rng) {
  earth::Geodetic g{rng->Uniform(-1.2, 1.2), rng->Uniform(-3.0, 3.0), rng->Uniform(-50, 200)};
  ImuState s;
  s.p_w = earth::GeodeticToEcef(g);
  s.q_wb = so3::ExpQuat(Eigen::Vector3d(rng->Uniform(0, 3.0) * rng->UnitVec3()));
  s.v_w = rng->UniformVec3(-10, 10);
  s.bias.gyro = rng->UniformVec3(-0.01, 0.01);
  s.bias.accel = rng->UniformVec3(-0.2, 0.2);
  return s;
}

/// Preintegrates 1 s at 100 Hz of a rotating, accelerating body seen from state s (constant in
/// body axes: rate w_b and force f_b with a small oscillation), with the given options.
inline Preintegrator OneSecond(const PreintegrationOptions& o, const ImuBias& lin = {}) {
  Preintegrator pim(o, lin);
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    ImuIncrement inc;
    inc.dt = 10'000'000;
    inc.dtheta =
        0.01 * Eigen::Vector3d(0.1 * std::sin(2.0 * t), -0.05, 0.2 + 0.1 * std::cos(3.0 * t));
    inc.dv = 0.01 * Eigen::Vector3d(0.3 * std::cos(t), 0.1, -9.8 + 0.5 * std::sin(1.5 * t));
    pim.Integrate(inc);
  }
  return pim;
}

}  // namespace seanav::factors::test_util
