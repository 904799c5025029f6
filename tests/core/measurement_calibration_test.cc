// The lever arm and time offset blocks (core/measurement_calibration.h) against independent
// references: the time offset's first-order prediction against the state integrated back along
// its exact ECEF kinematics (its error must fall as dt^2), and the lever arm's columns against
// central differences of the kind built with a displaced lever arm.
#include "seanav/core/measurement_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/core/so3.h"

namespace seanav {
namespace {

const Eigen::Vector3d kLever(0.5, -0.3, -2.0);
const Eigen::Vector3d kW(0.02, -0.05, 0.2);  // rad/s, body rate w.r.t. inertial space
const Eigen::Vector3d kF(0.8, -1.5, -9.9);   // m/s^2, specific force

// A vessel's attitude (roll 3, pitch -2, yaw 110 deg) at 40 deg north, moving at 6.7 m/s.
ImuState SomeState() {
  ImuState s;
  const double lat = 0.7, lon = 0.2;
  s.p_w = earth::GeodeticToEcef(earth::Geodetic{lat, lon, 30.0});
  const Eigen::Matrix3d C_en = earth::RotationEcefFromNed(lat, lon);
  const Eigen::Matrix3d C_nb = (Eigen::AngleAxisd(1.92, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-0.035, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.052, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  s.q_wb = Eigen::Quaterniond(C_en * C_nb);
  s.v_w = Eigen::Vector3d(3.0, -6.0, 2.0);
  s.bias.gyro = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  s.bias.accel = Eigen::Vector3d(0.05, -0.02, 0.1);
  return s;
}

// Integrates the ECEF kinematics with the rates held (raw rates kW + b_g, kF + b_a read at the
// state's biases) from s over `dt` (negative: backwards), by RK4 in n steps: dp = v,
// dR = R [w_ib]x - [w_ie]x R, dv = R f + g(p) - 2 w_ie x v, with g the normal gravity in ECEF.
ImuState Integrate(const ImuState& s, double dt, int n) {
  const Eigen::Vector3d W(0, 0, earth::wgs84::kOmegaIe);
  struct X {
    Eigen::Vector3d p, v;
    Eigen::Matrix3d R;
  };
  const auto rate = [&](const X& x) {
    X d;
    d.p = x.v;
    d.R = x.R * so3::Hat(kW) - so3::Hat(W) * x.R;
    d.v = x.R * kF + earth::NormalGravityEcef(x.p) - 2.0 * W.cross(x.v);
    return d;
  };
  const auto add = [](const X& x, const X& d, double h) {
    return X{x.p + h * d.p, x.v + h * d.v, x.R + h * d.R};
  };
  X x{s.p_w, s.v_w, s.q_wb.toRotationMatrix()};
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const X k1 = rate(x), k2 = rate(add(x, k1, h / 2)), k3 = rate(add(x, k2, h / 2)),
            k4 = rate(add(x, k3, h));
    x.p += h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
    x.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    x.R += h / 6 * (k1.R + 2 * k2.R + 2 * k3.R + k4.R);
  }
  ImuState out = s;
  out.p_w = x.p;
  out.v_w = x.v;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(x.R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out.q_wb = Eigen::Quaterniond(Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose()));
  return out;
}

MeasurementContext ContextAt(const EarthModel& earth, const ImuState& s) {
  // Raw rates and the biases removed: the model reads w = kW exactly at s's biases.
  return MakeContext(earth, s, kW, kF, ImuBias{});
}

TEST(MeasurementCalibration, TheTimeOffsetIsTheStateOneOffsetEarlierToFirstOrder) {
  const EarthModel earth{EarthModelOptions{}};
  const StateLayout layout({"time_offset"});
  ImuState s = SomeState();
  s.bias = {};  // the context's rates are then the true ones
  const MeasurementContext c = ContextAt(earth, s);
  const GnssPositionModel pos(kLever);
  const GnssVelocityModel vel(kLever);
  for (const MeasurementModel* m :
       {static_cast<const MeasurementModel*>(&pos), static_cast<const MeasurementModel*>(&vel)}) {
    // z: what a perfect sensor reads at s.
    const Eigen::VectorXd z = m->Predict(s, c);
    double err[2];
    const double dts[2] = {0.04, 0.02};
    for (int i = 0; i < 2; ++i) {
      const double dt = dts[i];
      // Stamped t on the sensor's clock, valid at t - dt on the IMU's: the exact innovation is
      // that of the state dt earlier.
      const ImuState earlier = Integrate(s, -dt, 400);
      const Eigen::VectorXd y_exact = m->Innovation(earlier, c, z, nullptr);
      Eigen::VectorXd cal(1);
      cal << dt;
      const Eigen::VectorXd y =
          CalibratedInnovation(*m, earth, s, c, z, layout, cal, true, nullptr);
      err[i] = (y - y_exact).norm();
      // The first-order term itself is large (metres, m/s): the test sees it.
      EXPECT_GT(y_exact.norm(), 50 * err[i]) << m->kind() << " dt " << dt;
      // Off the sensor's clock the block does nothing.
      const Eigen::VectorXd y0 =
          CalibratedInnovation(*m, earth, s, c, z, layout, cal, false, nullptr);
      EXPECT_EQ(y0, m->Innovation(s, c, z, nullptr));
    }
    // Second order: halving dt quarters the error (not halves it).
    EXPECT_NEAR(err[0] / err[1], 4.0, 0.4) << m->kind() << ": " << err[0] << ", " << err[1];
  }
}

TEST(MeasurementCalibration, ColumnsMatchCentralDifferences) {
  const EarthModel earth{EarthModelOptions{}};
  const StateLayout layout({"gyro_scale", "lever_arm", "time_offset"});
  const ImuState s = SomeState();
  const MeasurementContext c = ContextAt(earth, s);
  Eigen::VectorXd cal = Eigen::VectorXd::Zero(layout.dim() - kErrorStateDim);
  const int l = layout.Offset("lever_arm"), t = layout.Offset("time_offset");
  cal.segment<3>(l - kErrorStateDim) = Eigen::Vector3d(0.05, 0.1, -0.2);
  cal(t - kErrorStateDim) = 0.03;
  for (bool velocity : {false, true}) {
    const auto make = [&](const Eigen::Vector3d& lever) -> std::unique_ptr<MeasurementModel> {
      if (velocity) return std::make_unique<GnssVelocityModel>(lever);
      return std::make_unique<GnssPositionModel>(lever);
    };
    const std::unique_ptr<MeasurementModel> m = make(kLever);
    const Eigen::VectorXd z = m->Predict(s, c) + Eigen::Vector3d(0.3, -0.1, 0.2);
    Eigen::MatrixXd H;
    const Eigen::VectorXd y = CalibratedInnovation(*m, earth, s, c, z, layout, cal, true, &H);
    ASSERT_EQ(H.rows(), 3);
    ASSERT_EQ(H.cols(), layout.dim());
    // The lever arm correction acts as the kind's own lever arm: differences of a kind built
    // with the lever arm moved (no block at all, the time offset applied the same way). The
    // columns leave out dt_est d(H xdot)/dl, dt_est |w| of the column (here 0.03 s x 0.21 rad/s:
    // 0.6%); at dt_est = 0 they are exact.
    const StateLayout time_only({"time_offset"});
    Eigen::VectorXd cal_t(1);
    cal_t << cal(t - kErrorStateDim);
    const double h =
        1e-2;  // h is linear in the lever arm: a large step, no round-off in ECEF metres
    const Eigen::Vector3d dl = cal.segment<3>(l - kErrorStateDim);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
      const std::unique_ptr<MeasurementModel> mp = make(kLever + dl + e),
                                              mm = make(kLever + dl - e);
      const Eigen::VectorXd yp =
          CalibratedInnovation(*mp, earth, s, c, z, time_only, cal_t, true, nullptr);
      const Eigen::VectorXd ym =
          CalibratedInnovation(*mm, earth, s, c, z, time_only, cal_t, true, nullptr);
      // y ~ H d: H = -dy/d(estimate).
      const Eigen::Vector3d fd = -(yp - ym) / (2 * h);
      const double left_out = cal_t(0) * kW.norm() * (1.0 + fd.norm());
      EXPECT_LT((H.col(l + i) - fd).norm(), 1.5 * left_out) << "velocity " << velocity;
      // At dt_est = 0, exactly.
      Eigen::VectorXd c0 = cal;
      c0(t - kErrorStateDim) = 0.0;
      Eigen::MatrixXd H0;
      CalibratedInnovation(*m, earth, s, c, z, layout, c0, true, &H0);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
      const Eigen::Vector3d fd0 =
          -(CalibratedInnovation(*mp, earth, s, c, z, time_only, zero, true, nullptr) -
            CalibratedInnovation(*mm, earth, s, c, z, time_only, zero, true, nullptr)) /
          (2 * h);
      EXPECT_LT((H0.col(l + i) - fd0).norm(), 1e-6 * (1.0 + fd0.norm())) << "velocity " << velocity;
      // And the same lever arm gives the same y.
      if (i == 0) {
        const std::unique_ptr<MeasurementModel> m0 = make(kLever + dl);
        const Eigen::VectorXd y0 =
            CalibratedInnovation(*m0, earth, s, c, z, time_only, cal_t, true, nullptr);
        EXPECT_LT((y - y0).norm(), 1e-9);
      }
    }
    // The time offset's column: y is linear in the estimate, H = -dy/d(dt).
    Eigen::VectorXd cp = cal, cm = cal;
    cp(t - kErrorStateDim) += 1e-3;
    cm(t - kErrorStateDim) -= 1e-3;
    const Eigen::VectorXd fd_t =
        -(CalibratedInnovation(*m, earth, s, c, z, layout, cp, true, nullptr) -
          CalibratedInnovation(*m, earth, s, c, z, layout, cm, true, nullptr)) /
        2e-3;
    EXPECT_LT((H.col(t) - fd_t).norm(), 1e-9 * (1.0 + fd_t.norm()));
    EXPECT_GT(fd_t.norm(), 1.0);  // m/s or m/s^2: not a zero column
    // The IMU block's columns are the caller's (zero here); the tangent's are the model's.
    EXPECT_TRUE(H.middleCols(layout.Offset("gyro_scale"), 3).isZero());
  }
}

TEST(MeasurementCalibration, WithoutTheBlocksItIsTheModelsInnovation) {
  const EarthModel earth{EarthModelOptions{}};
  const StateLayout layout({"gyro_scale"});
  const ImuState s = SomeState();
  const MeasurementContext c = ContextAt(earth, s);
  const GnssVelocityModel m(kLever);
  const Eigen::VectorXd z = Eigen::Vector3d(1, 2, 3);
  Eigen::MatrixXd H, H15;
  const Eigen::VectorXd y =
      CalibratedInnovation(m, earth, s, c, z, layout, Eigen::Vector3d(0.01, 0, 0), true, &H);
  EXPECT_EQ(y, m.Innovation(s, c, z, &H15));
  EXPECT_EQ(Eigen::MatrixXd(H.leftCols<15>()), H15);
}

}  // namespace
}  // namespace seanav
