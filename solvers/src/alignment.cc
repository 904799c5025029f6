// Alignment at sea (solvers/include/seanav/solvers/alignment.h has the maths; docs/alignment.md
// the figures).
#include "seanav/solvers/alignment.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "seanav/core/earth.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/so3.h"

namespace seanav {

const char* AlignmentMethodName(AlignmentMethod m) {
  switch (m) {
    case AlignmentMethod::kGiven:
      return "given";
    case AlignmentMethod::kWahba:
      return "wahba";
    case AlignmentMethod::kLevelCog:
      return "level_cog";
  }
  return "?";
}

bool ParseAlignmentMethod(const std::string& name, AlignmentMethod* m) {
  for (AlignmentMethod c :
       {AlignmentMethod::kGiven, AlignmentMethod::kWahba, AlignmentMethod::kLevelCog}) {
    if (name == AlignmentMethodName(c)) {
      *m = c;
      return true;
    }
  }
  return false;
}

std::string AlignmentOptions::Validate() const {
  if (!(window > 0.0) || !std::isfinite(window)) return "alignment window must be > 0 s";
  if (!(min_speed > 0.0) || !std::isfinite(min_speed)) return "alignment min_speed must be > 0 m/s";
  if (!(leeway_sigma > 0.0) || !(leeway_sigma < M_PI))
    return "alignment leeway_sigma must be in (0, pi) rad";
  if (!(max_yaw_sigma >= 0.0) || !std::isfinite(max_yaw_sigma))
    return "alignment max_yaw_sigma must be >= 0 rad (0: leeway_sigma)";
  if (!(min_attitude_sigma > 0.0) || !(min_attitude_sigma < M_PI))
    return "alignment min_attitude_sigma must be in (0, pi) rad";
  return {};
}

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

/// One fix of the window with everything integrated up to its time of validity.
struct WindowFix {
  TimeNs t = 0;               ///< time of validity (ns)
  double s = 0.0;             ///< s from the window's first fix
  Vec3 pos = Vec3::Zero();    ///< antenna, EarthModel convention
  Vec3 v_ant = Vec3::Zero();  ///< antenna velocity in n (m/s): the fix's, or differenced
  Vec3 sigma_pos = Vec3::Zero(), sigma_vel = Vec3::Zero();
  Vec3 w_ie_n = Vec3::Zero();     ///< Earth rate in n here (rad/s)
  Mat3 C_n0n = Mat3::Identity();  ///< n at this fix in the frozen n0
  Vec3 G_n0 = Vec3::Zero();       ///< int C_n0n (g_n - w_ie x v_n) ds (m/s)
  Vec3 H_n0 = Vec3::Zero();       ///< int G (m)
  Vec3 U_n0 = Vec3::Zero();       ///< int C_n0n v_ant ds (m)
  // Body side (BodySide).
  Mat3 C_b0b = Mat3::Identity();  ///< body here in the frozen b0 (gyros)
  Vec3 alpha_b0 = Vec3::Zero();   ///< int C_b0b f_b ds (m/s)
  Vec3 A_b0 = Vec3::Zero();       ///< int int C_b0b f_b (m)
  Vec3 w_b = Vec3::Zero();        ///< gyro rate at t, interpolated between row centres (rad/s)
};

Mat3 Rz(double a) { return so3::MatrixFromEuler(a, 0.0, 0.0); }

double WrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// The window's fixes with the navigation-frame integrals (header comment).
std::vector<WindowFix> NavigationSide(const Dataset& d, const AlignmentOptions& o,
                                      const EarthModel& E, bool* velocity_form) {
  if (d.imu.size() < 2) throw std::invalid_argument("alignment: fewer than 2 IMU rows");
  const TimeNs latency = SecondsToNs(d.info.gnss.latency);
  const TimeNs t_first = d.imu.front().t;
  const TimeNs t_limit = std::min(t_first + SecondsToNs(o.window), d.imu.back().t);
  std::vector<WindowFix> w;
  bool all_velocity = true;
  for (const GnssFix& f : d.gnss) {
    const TimeNs tv = f.t - latency;
    if (tv < t_first) continue;
    if (tv > t_limit) break;
    WindowFix x;
    x.t = tv;
    x.pos = E.FromGeodetic(f.pos);
    x.v_ant = f.v_n;
    x.sigma_pos = f.sigma_pos;
    x.sigma_vel = f.sigma_vel;
    all_velocity = all_velocity && f.has_velocity;
    w.push_back(x);
  }
  *velocity_form = all_velocity;
  // Velocities with a latency of their own (GnssSetup::velocity_latency) were valid at another
  // time than the positions: each is moved to its position's time by linear interpolation
  // between the velocities valid around it (the nearest at the ends).
  const TimeNs velocity_shift = SecondsToNs(d.info.gnss.VelocityLatency()) - latency;
  if (all_velocity && velocity_shift != 0 && w.size() > 1) {
    std::vector<TimeNs> tv;
    std::vector<Vec3> v;
    for (const WindowFix& x : w) {
      tv.push_back(x.t - velocity_shift);
      v.push_back(x.v_ant);
    }
    for (WindowFix& x : w) {
      const auto it = std::lower_bound(tv.begin(), tv.end(), x.t);
      if (it == tv.begin()) {
        x.v_ant = v.front();
      } else if (it == tv.end()) {
        x.v_ant = v.back();
      } else {
        const std::size_t j = static_cast<std::size_t>(it - tv.begin());
        const double s =
            static_cast<double>(x.t - tv[j - 1]) / static_cast<double>(tv[j] - tv[j - 1]);
        x.v_ant = v[j - 1] + s * (v[j] - v[j - 1]);
      }
    }
  }
  const std::size_t need = all_velocity ? 3 : 4;
  if (w.size() < need) {
    std::ostringstream m;
    m << "alignment: " << w.size() << " GNSS fixes within the " << o.window
      << " s window from the first IMU row at " << NsToSeconds(t_first) << " s; need " << need
      << (all_velocity ? " (fixes with velocity)" : " (fixes without velocity)");
    throw std::invalid_argument(m.str());
  }
  const std::size_t n = w.size();
  const TimeNs t0 = w.front().t;
  for (WindowFix& x : w) x.s = NsToSeconds(x.t - t0);
  if (!all_velocity) {
    // Antenna velocity by central differences of positions over up to kSpan fixes either side
    // (fewer at the ends): for the Coriolis term, the course over ground and level_cog's
    // velocity. A central difference over a circular arc points along the tangent at its
    // centre; at the ends it is one-sided and lags by half its span.
    constexpr std::size_t kSpan = 5;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k >= kSpan ? k - kSpan : 0, b = std::min(n - 1, k + kSpan);
      w[k].v_ant = E.Difference(w[b].pos, w[a].pos) / (w[b].s - w[a].s);
      w[k].sigma_vel = w[k].sigma_pos * std::sqrt(2.0) / (w[b].s - w[a].s);
    }
  }
  const double W = E.flat() ? 0.0 : earth::wgs84::kOmegaIe;
  const earth::Geodetic g0 = E.ToGeodetic(w.front().pos);
  const Mat3 C_ne0 = earth::RotationEcefFromNed(g0.lat, g0.lon).transpose();
  const Vec3 r0_e = earth::GeodeticToEcef(g0);
  const Mat3 Kz = so3::Hat(Vec3::UnitZ());
  Vec3 h_prev = Vec3::Zero(), q_prev = Vec3::Zero(), by_parts = Vec3::Zero();
  for (std::size_t j = 0; j < n; ++j) {
    WindowFix& x = w[j];
    Vec3 dr;  // antenna displacement from the first fix: ECEF (m), or NED (flat)
    if (E.flat()) {
      dr = x.pos - w.front().pos;
    } else {
      const earth::Geodetic g = E.ToGeodetic(x.pos);
      x.C_n0n = C_ne0 * Rz(W * x.s) * earth::RotationEcefFromNed(g.lat, g.lon);
      dr = earth::GeodeticToEcef(g) - r0_e;
    }
    x.w_ie_n = E.EarthRate(x.pos);
    const Vec3 h = x.C_n0n * (E.Gravity(x.pos) - x.w_ie_n.cross(x.v_ant));
    const Vec3 q = Rz(W * x.s) * Kz * dr;  // integrand of the by-parts term
    if (j > 0) {
      const WindowFix& p = w[j - 1];
      const double ds = x.s - p.s;
      x.G_n0 = p.G_n0 + 0.5 * ds * (h_prev + h);
      x.H_n0 = p.H_n0 + 0.5 * ds * (p.G_n0 + x.G_n0);
      by_parts += 0.5 * ds * (q_prev + q);
    }
    // int Rz(W s) v_e ds = Rz(W t) dr(t) - W int Rz(W s) [z]x dr(s) ds (by parts).
    x.U_n0 = E.flat() ? dr : Vec3(C_ne0 * (Rz(W * x.s) * dr - W * by_parts));
    h_prev = h;
    q_prev = q;
  }
  return w;
}

/// The body side at each fix from the IMU rows less the biases b_g (rad/s) and b_a (m/s^2):
/// core's strapdown in a non-rotating, gravity-free flat frame started at the identity
/// integrates exactly C_b0b, int C_b0b f_b and its integral (with coning and sculling).
void BodySide(const Dataset& d, const Vec3& b_g, const Vec3& b_a, std::vector<WindowFix>* fixes) {
  std::vector<WindowFix>& w = *fixes;
  const std::size_t n = w.size();
  const TimeNs t0 = w.front().t;
  MechanizationOptions mo;
  mo.earth.flat_earth = true;
  mo.earth.flat_gravity = 0.0;
  NavState s0;
  s0.t = t0;
  Strapdown sd(mo, s0);
  const auto row = [&](std::size_t i) {
    ImuSample r = d.imu[i];
    r.w_b -= b_g;
    r.f_b -= b_a;
    return r;
  };
  const auto centre = [&](std::size_t i) {
    return 0.5 * (NsToSeconds(d.imu[i - 1].t) + NsToSeconds(d.imu[i].t));
  };
  TimeNs t_cur = t0;
  std::size_t k = 0;
  for (std::size_t i = 1; i < d.imu.size() && k < n; ++i) {
    if (d.imu[i].t < t0) continue;
    const ImuSample r = row(i);
    const ImuIncrement inc = ImuIncrement::FromSample(r, d.imu[i - 1].t);
    if (inc.dt <= 0) throw std::invalid_argument("alignment: IMU times not increasing");
    while (k < n && w[k].t <= d.imu[i].t) {
      if (w[k].t > t_cur) {
        sd.Step(inc.Part(w[k].t - t_cur));
        t_cur = w[k].t;
      }
      w[k].C_b0b = sd.state().q_nb.toRotationMatrix();
      w[k].alpha_b0 = sd.state().v_n;
      w[k].A_b0 = sd.state().pos_llh_or_ned;
      // The rate at t, linear between the centres of this row and its neighbour.
      const double t = NsToSeconds(w[k].t);
      std::size_t j = t >= centre(i) ? i + 1 : i - 1;
      if (j < 1 || j >= d.imu.size()) j = i;
      if (j == i) {
        w[k].w_b = r.w_b;
      } else {
        const double u = (t - centre(i)) / (centre(j) - centre(i));
        w[k].w_b = (1.0 - u) * r.w_b + u * row(j).w_b;
      }
      ++k;
    }
    if (k < n && d.imu[i].t > t_cur) {
      sd.Step(inc.Part(d.imu[i].t - t_cur));
      t_cur = d.imu[i].t;
    }
  }
  if (k < n) throw std::invalid_argument("alignment: the IMU rows end before the window's fixes");
}

/// Projection removing span{1} (velocity form) or span{1, s} (position form) across fixes.
Eigen::MatrixXd NuisanceBasis(const std::vector<WindowFix>& w, bool velocity_form) {
  Eigen::MatrixXd X(w.size(), velocity_form ? 1 : 2);
  for (std::size_t k = 0; k < w.size(); ++k) {
    X(k, 0) = 1.0;
    if (!velocity_form) X(k, 1) = w[k].s;
  }
  return X;
}

/// The attitude variance of the IMU errors that the bias sensitivities (Align) leave out:
/// gyro white noise over T and the unmodelled gyro terms (bias instability, g-sensitivity,
/// scale factor times the angle turned) on all axes; the unmodelled accelerometer tilt
/// (bias instability / g, misalignment, vertical coupling) on north and east.
Mat3 UnmodelledAttitudeVariance(const DatasetInfo& info, double T, double g, double turned) {
  const ImuNoiseParams& p = info.imu_noise;
  const ImuUnmodelledErrors& u = info.imu_unmodelled;
  const double gyro = p.gyro_noise * p.gyro_noise * T + std::pow(u.gyro_bias_instability * T, 2) +
                      std::pow(u.gyro_g_sensitivity * g * T, 2) +
                      std::pow(u.gyro_scale * turned, 2);
  const double tilt = std::pow(u.accel_bias_instability / g, 2) +
                      std::pow(u.accel_misalignment, 2) + std::pow(u.accel_vertical_coupling, 2);
  Mat3 P = gyro * Mat3::Identity();
  P(0, 0) += tilt;
  P(1, 1) += tilt;
  return P;
}

/// C_nb at the window's last fix for a frozen-frame attitude C_n0b0.
Mat3 EndAttitude(const std::vector<WindowFix>& w, const Mat3& C_n0b0) {
  return w.back().C_n0n.transpose() * C_n0b0 * w.back().C_b0b;
}

/// The IMU's velocity (m/s, in n) at a fix from the antenna's, given C_n0b0:
/// v_ant - C_nb (w_eb x l_b), w_eb = w_ib - C_bn w_ie.
Vec3 ImuVelocity(const WindowFix& x, const Mat3& C_n0b0, const Vec3& l) {
  const Mat3 C_nb = x.C_n0n.transpose() * C_n0b0 * x.C_b0b;
  return x.v_ant - C_nb * (x.w_b - C_nb.transpose() * x.w_ie_n).cross(l);
}

/// Wahba's problem over the window (header comment): C_n0b0, and the Gauss-Newton information
/// of its left error in n0 with the residual's variance per component. Two passes: the second
/// takes the Earth-rate part of the lever-arm rate with the first pass's attitude.
struct WahbaSolution {
  Mat3 C = Mat3::Identity();
  Mat3 info = Mat3::Zero();  ///< sum [C a]x^T [C a]x over the projected vectors
  double sigma2 = 0.0;       ///< residual variance per component
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();
  Vec3 v0 = Vec3::Zero();  ///< position form: v_n(t0) of the IMU, in n0 (m/s)
  double sigma_v0 = 0.0;   ///< its sigma per component (m/s)
  bool ok = false;         ///< enough degrees of freedom
};

WahbaSolution SolveWahba(const std::vector<WindowFix>& w, bool velocity_form, const Vec3& l) {
  const std::size_t n = w.size();
  const Eigen::MatrixXd X = NuisanceBasis(w, velocity_form);
  const Eigen::MatrixXd XtX_inv = (X.transpose() * X).inverse();
  const Eigen::MatrixXd P =
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)) -
      X * XtX_inv * X.transpose();
  WahbaSolution sol;
  Eigen::Matrix3Xd Y(3, n), A(3, n);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < n; ++k) {
      const WindowFix& x = w[k];
      const Eigen::Index c = static_cast<Eigen::Index>(k);
      if (velocity_form) {
        const Vec3 w_eb =
            pass == 0
                ? x.w_b
                : Vec3(x.w_b - (x.C_n0n.transpose() * sol.C * x.C_b0b).transpose() * x.w_ie_n);
        Y.col(c) = x.C_n0n * x.v_ant - x.G_n0;
        A.col(c) = x.alpha_b0 + x.C_b0b * w_eb.cross(l);
      } else {
        Y.col(c) = x.U_n0 - x.H_n0;
        A.col(c) = x.A_b0 + x.C_b0b * l;
      }
    }
    const Eigen::Matrix3Xd Yp = Y * P, Ap = A * P;
    Eigen::JacobiSVD<Mat3> svd(Yp * Ap.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    const double det = svd.matrixU().determinant() * svd.matrixV().determinant();
    sol.C = svd.matrixU() * Vec3(1.0, 1.0, det).asDiagonal() * svd.matrixV().transpose();
    sol.singular_values = svd.singularValues();
    const double dof = 3.0 * static_cast<double>(n) - 3.0 * static_cast<double>(X.cols()) - 3.0;
    sol.ok = dof > 0.0;
    sol.sigma2 = sol.ok ? (Yp - sol.C * Ap).squaredNorm() / dof : 0.0;
    sol.info.setZero();
    for (Eigen::Index k = 0; k < Ap.cols(); ++k) {
      const Vec3 b = sol.C * Ap.col(k);
      sol.info += b.squaredNorm() * Mat3::Identity() - b * b.transpose();
    }
    if (!velocity_form) {
      // The nuisance fit: Y - C A = c + v0 s.
      const Eigen::MatrixXd beta = XtX_inv * X.transpose() * (Y - sol.C * A).transpose();
      sol.v0 = beta.row(1).transpose();
      sol.sigma_v0 = std::sqrt(sol.sigma2 * XtX_inv(1, 1));
    }
  }
  return sol;
}

/// level_cog's C_n0b0: tilt from the gyro-compensated mean specific force (C_n0b0 alpha(T) =
/// -G(T) when the velocity change over the window is ignored), yaw from the course over ground
/// of every fix at min_speed, each carried through the gyros. Throws if no fix is fast enough.
struct LevelSolution {
  Mat3 C = Mat3::Identity();
  double spread = 0.0;      ///< rad, standard deviation of the per-fix heading offsets
  std::size_t fixes = 0;    ///< fixes whose course was used
  double tilt_bound = 0.0;  ///< rad, |dv_h| / |G|
};

LevelSolution SolveLevelCog(const std::vector<WindowFix>& w, const AlignmentOptions& o,
                            const Vec3& l) {
  const WindowFix& last = w.back();
  LevelSolution sol;
  sol.C = Eigen::Quaterniond::FromTwoVectors(last.alpha_b0, -last.G_n0).toRotationMatrix();
  // Twice: the second pass takes the lever-arm velocity with the heading of the first.
  for (int pass = 0; pass < 2; ++pass) {
    double sum_s = 0.0, sum_c = 0.0;
    std::vector<double> offsets;
    for (const WindowFix& x : w) {
      const Vec3 v = ImuVelocity(x, sol.C, l);
      // Fast enough, and well above the velocity's noise (differenced positions are noisy).
      const double floor = std::max(o.min_speed, 3.0 * x.sigma_vel.head<2>().maxCoeff());
      if (v.head<2>().norm() < floor) continue;
      const Mat3 C_nb = x.C_n0n.transpose() * sol.C * x.C_b0b;
      const double off = WrapPi(std::atan2(v(1), v(0)) - so3::EulerFromMatrix(C_nb).yaw);
      offsets.push_back(off);
      sum_s += std::sin(off);
      sum_c += std::cos(off);
    }
    if (offsets.empty()) {
      std::ostringstream m;
      m << "alignment: level_cog needs a speed over ground of at least " << o.min_speed
        << " m/s (and 3 velocity sigmas) at some fix between " << NsToSeconds(w.front().t)
        << " and " << NsToSeconds(last.t) << " s; there is none";
      throw std::invalid_argument(m.str());
    }
    const double mean = std::atan2(sum_s, sum_c);
    double ss = 0.0;
    for (double off : offsets) ss += std::pow(WrapPi(off - mean), 2);
    sol.spread = offsets.size() > 1 ? std::sqrt(ss / static_cast<double>(offsets.size() - 1)) : 0.0;
    sol.fixes = offsets.size();
    // About the mean gravity direction, which the tilt fixed (not n0's down: n turns by
    // w_ie T against n0 over the window, 0.25 deg in 60 s).
    sol.C = Eigen::AngleAxisd(mean, last.G_n0.normalized()).toRotationMatrix() * sol.C;
  }
  // The tilt from ignoring the IMU's velocity change over the window: |dv_h| / |G|.
  const Vec3 dv = last.C_n0n * ImuVelocity(last, sol.C, l) - ImuVelocity(w.front(), sol.C, l);
  const Vec3 down = -last.G_n0.normalized();
  sol.tilt_bound = (dv - dv.dot(down) * down).norm() / last.G_n0.norm();
  return sol;
}

/// The rest of the initial estimate at the last fix.
void FinishEstimate(const Dataset& d, const EarthModel& E, const WindowFix& last, const Mat3& C_nb,
                    const Vec3& v_imu, const Vec3& sigma_vel, const Mat3& P_att,
                    const AlignmentOptions& o, InitialEstimate* e) {
  const Vec3& l = d.info.gnss.lever_arm_b;
  e->t = last.t;
  e->q_nb = so3::QuatFromMatrix(C_nb);
  e->pos = E.ToGeodetic(E.Displace(last.pos, -C_nb * l));
  e->v_n = v_imu;
  e->b_g.setZero();
  e->b_a.setZero();
  e->sigma_b_g = Vec3::Constant(d.info.imu_noise.gyro_bias_sigma);
  e->sigma_b_a = Vec3::Constant(d.info.imu_noise.accel_bias_sigma);
  e->sigma.att = P_att.diagonal().cwiseMax(0.0).cwiseSqrt().cwiseMax(o.min_attitude_sigma);
  const double lever = l.norm() * e->sigma.att.maxCoeff();  // the lever arm turned by the error
  e->sigma.pos = (last.sigma_pos.cwiseAbs2().array() + lever * lever).sqrt();
  e->sigma.vel = sigma_vel;
}

}  // namespace

AlignmentResult Align(const Dataset& d, const AlignmentOptions& o) {
  const std::string err = o.Validate();
  if (!err.empty()) throw std::invalid_argument(err);
  AlignmentResult r;
  r.requested = o.method;
  if (o.method == AlignmentMethod::kGiven) {
    r.initial = d.info.initial;
    r.used = AlignmentMethod::kGiven;
    r.t_start = r.t_end = d.info.initial.t;
    r.note = "the data set's initial estimate";
    return r;
  }
  const EarthModel E(d.info.earth);
  const Vec3& l = d.info.gnss.lever_arm_b;
  bool velocity_form = false;
  std::vector<WindowFix> w = NavigationSide(d, o, E, &velocity_form);
  BodySide(d, Vec3::Zero(), Vec3::Zero(), &w);
  r.t_start = w.front().t;
  r.t_end = w.back().t;
  r.fixes = w.size();
  r.velocity_form = velocity_form;
  const WindowFix& last = w.back();
  const double T = last.s;
  const double g = last.G_n0.norm() / T;
  const Mat3 C_nn0 = last.C_n0n.transpose();
  const Mat3 P_unmodelled = UnmodelledAttitudeVariance(d.info, T, g, so3::Log(last.C_b0b).norm());
  // The attitude error a turn-on bias of one sigma on each gyro and accelerometer axis causes
  // at the end (first order, by re-solving with the rows corrected by it): the consider
  // covariance of the biases the alignment does not estimate.
  const auto bias_variance = [&](const auto& solve) {
    const Mat3 C_end = EndAttitude(w, solve(w));
    Mat3 P = Mat3::Zero();
    for (int i = 0; i < 6; ++i) {
      Vec3 b_g = Vec3::Zero(), b_a = Vec3::Zero();
      if (i < 3) {
        b_g(i) = d.info.imu_noise.gyro_bias_sigma;
      } else {
        b_a(i - 3) = d.info.imu_noise.accel_bias_sigma;
      }
      if (b_g.isZero() && b_a.isZero()) continue;
      std::vector<WindowFix> wb = w;
      BodySide(d, b_g, b_a, &wb);
      const Vec3 phi = so3::Log(Mat3(EndAttitude(wb, solve(wb)) * C_end.transpose()));
      P += phi * phi.transpose();
    }
    return P;
  };

  if (o.method == AlignmentMethod::kWahba) {
    const WahbaSolution s = SolveWahba(w, velocity_form, l);
    r.singular_values = s.singular_values;
    r.residual_rms = std::sqrt(s.sigma2);
    Mat3 P_n0 = Mat3::Constant(std::numeric_limits<double>::infinity());
    Eigen::SelfAdjointEigenSolver<Mat3> es(s.info);
    const bool observable = s.ok && es.eigenvalues()(0) > 1e-12 * es.eigenvalues()(2);
    if (observable) P_n0 = s.sigma2 * s.info.inverse();
    Mat3 P_att = C_nn0 * P_n0 * C_nn0.transpose() + P_unmodelled;
    if (observable)
      P_att += bias_variance(
          [&](const std::vector<WindowFix>& x) { return SolveWahba(x, velocity_form, l).C; });
    r.wahba_yaw_sigma = std::isfinite(P_att(2, 2)) ? std::sqrt(P_att(2, 2))
                                                   : std::numeric_limits<double>::infinity();
    const double limit = o.max_yaw_sigma > 0.0 ? o.max_yaw_sigma : o.leeway_sigma;
    if (r.wahba_yaw_sigma <= limit) {
      const Mat3 C_nb = EndAttitude(w, s.C);
      Vec3 v, sigma_vel;
      if (velocity_form) {
        v = ImuVelocity(last, s.C, l);
        sigma_vel = last.sigma_vel;
      } else {
        // The velocity formula from v_n(t0) of the nuisance fit to the end.
        v = C_nn0 * (s.v0 + last.G_n0 + s.C * last.alpha_b0);
        sigma_vel = Vec3::Constant(s.sigma_v0);
      }
      FinishEstimate(d, E, last, C_nb, v, sigma_vel, P_att, o, &r.initial);
      r.used = AlignmentMethod::kWahba;
      r.note = velocity_form ? "wahba, velocity form" : "wahba, position form";
      return r;
    }
    std::ostringstream m;
    m << "wahba: heading poorly observed over the window (yaw sigma "
      << r.wahba_yaw_sigma * earth::kRadToDeg << " deg > " << limit * earth::kRadToDeg
      << " deg; singular values " << r.singular_values.transpose() << "), fell back to level_cog";
    r.note = m.str();
  } else {
    r.note = "level_cog";
  }
  const LevelSolution s = SolveLevelCog(w, o, l);
  r.cog_fixes = s.fixes;
  r.level_tilt_bound = s.tilt_bound;
  Mat3 P = P_unmodelled +
           bias_variance([&](const std::vector<WindowFix>& x) { return SolveLevelCog(x, o, l).C; });
  P(0, 0) += s.tilt_bound * s.tilt_bound;
  P(1, 1) += s.tilt_bound * s.tilt_bound;
  P(2, 2) += o.leeway_sigma * o.leeway_sigma + s.spread * s.spread / static_cast<double>(s.fixes);
  FinishEstimate(d, E, last, EndAttitude(w, s.C), ImuVelocity(last, s.C, l), last.sigma_vel, P, o,
                 &r.initial);
  r.used = AlignmentMethod::kLevelCog;
  return r;
}

AlignmentDropped ApplyAlignment(const AlignmentResult& result, Dataset* data) {
  AlignmentDropped n;
  const TimeNs t = result.initial.t;
  data->info.initial = result.initial;
  const auto before = [t](const auto& x) { return x.t <= t; };
  const auto drop = [&](auto* rows) {
    const auto it = std::remove_if(rows->begin(), rows->end(), before);
    const std::size_t k = static_cast<std::size_t>(rows->end() - it);
    rows->erase(it, rows->end());
    return k;
  };
  n.imu = drop(&data->imu);
  n.gnss = drop(&data->gnss);
  for (MeasurementSeries& s : data->series) n.series += drop(&s.rows);
  return n;
}

}  // namespace seanav
