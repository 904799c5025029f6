// AtBodyPoint (core/trajectory_io.h): the estimate moved to a point of the body. Checked against
// GeographicLib-free geometry (ECEF differences) and a numerical Jacobian of the point's
// position with respect to the error state (docs/conventions.md: C_nb = Exp(phi_n) C_nb,est,
// position errors north, east, down in metres).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "seanav/core/earth.h"
#include "seanav/core/error_state.h"
#include "seanav/core/so3.h"
#include "seanav/core/trajectory_io.h"

namespace seanav {
namespace {

constexpr double kDeg = earth::kDegToRad;

EstimateEpoch Epoch() {
  EstimateEpoch e;
  e.pos = {59.5 * kDeg, 10.6 * kDeg, 12.0};
  e.q_nb = so3::QuatFromEuler(40 * kDeg, 3 * kDeg, -5 * kDeg);
  Eigen::Matrix<double, 15, 15> A = Eigen::Matrix<double, 15, 15>::Random();
  e.P = A * A.transpose() * 0.01 + Eigen::Matrix<double, 15, 15>::Identity() * 1e-4;
  e.has_covariance = true;
  return e;
}

// ECEF of the point l_b of a state perturbed by dp (NED m at the estimate) and phi (n).
Eigen::Vector3d PointEcef(const EstimateEpoch& e, const Eigen::Vector3d& l_b,
                          const Eigen::Vector3d& dp, const Eigen::Vector3d& phi) {
  const earth::LocalNed ned(e.pos);
  const Eigen::Matrix3d C = so3::Exp(phi) * e.q_nb.toRotationMatrix();
  return ned.NedToEcef(dp + C * l_b);
}

TEST(AtBodyPoint, MovesPositionsAndMapsTheCovarianceThroughTheAttitude) {
  Trajectory t;
  t.estimator = "test";
  t.epochs.push_back(Epoch());
  StateEstimate dense = Epoch();
  t.dense.push_back(dense);
  const Eigen::Vector3d l_b(12.0, -1.5, -4.0);  // a mast top forward and above the IMU
  const Trajectory m = AtBodyPoint(t, l_b);
  const EstimateEpoch& e = t.epochs[0];
  const EstimateEpoch& p = m.epochs[0];

  // Position: the point's, whichever way computed (ECEF of p + C l).
  const Eigen::Vector3d want = PointEcef(e, l_b, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LT((earth::GeodeticToEcef(p.pos) - want).norm(), 1e-6);
  EXPECT_LT((earth::GeodeticToEcef(m.dense[0].pos) - want).norm(), 1e-6);
  EXPECT_EQ(p.q_nb.coeffs(), e.q_nb.coeffs());
  EXPECT_EQ(p.v_n, e.v_n);

  // Covariance: J P J^T with J the numerical Jacobian of the point's NED position (in the
  // tangent plane at the moved point) with respect to the 15 error states.
  const earth::LocalNed at_point(p.pos);
  Eigen::Matrix<double, 15, 15> J = Eigen::Matrix<double, 15, 15>::Identity();
  const double h = 1e-3;  // central differences: O(h^2 |l|) truncation, ECEF rounding / h
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d(k) = h;
    const Eigen::Vector3d z = Eigen::Vector3d::Zero();
    J.block<3, 1>(kPos, kPos + k) = (at_point.EcefToNed(PointEcef(e, l_b, d, z)) -
                                     at_point.EcefToNed(PointEcef(e, l_b, -d, z))) /
                                    (2 * h);
    J.block<3, 1>(kPos, kAtt + k) = (at_point.EcefToNed(PointEcef(e, l_b, z, d)) -
                                     at_point.EcefToNed(PointEcef(e, l_b, z, -d))) /
                                    (2 * h);
  }
  const Eigen::Matrix<double, 15, 15> P_want = J * e.P * J.transpose();
  EXPECT_LT((p.P - P_want).cwiseAbs().maxCoeff(), 1e-5 * P_want.cwiseAbs().maxCoeff())
      << (p.P - P_want).topLeftCorner<3, 9>();
  // Not the identity: the lever arm really moves the position covariance.
  const Eigen::Matrix3d moved = (p.P - e.P).block<3, 3>(kPos, kPos);
  EXPECT_GT(moved.norm(), 1e-3);
}

TEST(AtBodyPoint, RefusesTrajectoriesWithoutAttitude) {
  Trajectory t;
  t.estimator = "gnss";
  t.antenna_positions = true;
  t.epochs.push_back(Epoch());
  EXPECT_THROW(AtBodyPoint(t, Eigen::Vector3d(1, 0, 0)), std::invalid_argument);
  // The zero point is the IMU itself: nothing to move, nothing refused.
  EXPECT_NO_THROW(AtBodyPoint(t, Eigen::Vector3d::Zero()));
}

}  // namespace
}  // namespace seanav
