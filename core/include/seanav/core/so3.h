// SO(3) maths, templated on the scalar so that ceres::Jet (autodiff) can use the same code.
//
// Conventions (docs/conventions.md): Hamilton quaternions, active rotations, R_ab rotates
// b-vectors into a. The tangent space is the full rotation vector phi (rad), Exp(phi) rotates
// by |phi| about phi/|phi|. Formulas: Barfoot, "State Estimation for Robotics" (2017), Sec. 7.1
// (Rodrigues, left/right Jacobians); Sola, "A micro Lie theory" (arXiv:1812.01537), Eqs. 143-146.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace seanav::so3 {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Quat = Eigen::Quaternion<T>;

/// Small-angle threshold on theta^2 (rad^2) below which Taylor series replace the closed forms.
/// Chosen so the first omitted Taylor term is below double rounding: theta^4 / 120 < 1e-17.
inline constexpr double kSmallAngleSq = 1e-8;

/// Skew-symmetric matrix: Hat(w) * v == w.cross(v).
template <typename Derived>
Mat3<typename Derived::Scalar> Hat(const Eigen::MatrixBase<Derived>& w) {
  using T = typename Derived::Scalar;
  Mat3<T> W;
  W << T(0), -w(2), w(1),  //
      w(2), T(0), -w(0),   //
      -w(1), w(0), T(0);
  return W;
}

/// Inverse of Hat, using the skew-symmetric part of W (so it is exact for skew input).
template <typename Derived>
Vec3<typename Derived::Scalar> Vee(const Eigen::MatrixBase<Derived>& W) {
  using T = typename Derived::Scalar;
  return Vec3<T>(T(0.5) * (W(2, 1) - W(1, 2)), T(0.5) * (W(0, 2) - W(2, 0)),
                 T(0.5) * (W(1, 0) - W(0, 1)));
}

/// Exp as a rotation matrix (Rodrigues): I + sin(t)/t [phi]x + (1 - cos t)/t^2 [phi]x^2.
template <typename Derived>
Mat3<typename Derived::Scalar> Exp(const Eigen::MatrixBase<Derived>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  const Mat3<T> K = Hat(phi);
  T a, b;  // sin(t)/t and (1-cos t)/t^2
  if (t2 < T(kSmallAngleSq)) {
    a = T(1) - t2 / T(6) + t2 * t2 / T(120);
    b = T(0.5) - t2 / T(24) + t2 * t2 / T(720);
  } else {
    const T t = sqrt(t2);
    const T sh = sin(t / T(2)) / t;  // 1 - cos t = 2 sin^2(t/2): no cancellation at small t
    a = sin(t) / t;
    b = T(2) * sh * sh;
  }
  return Mat3<T>::Identity() + a * K + b * K * K;
}

/// Exp as a unit quaternion: [cos(t/2), sin(t/2) phi/t].
template <typename Derived>
Quat<typename Derived::Scalar> ExpQuat(const Eigen::MatrixBase<Derived>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  T w, s;  // cos(t/2) and sin(t/2)/t
  if (t2 < T(kSmallAngleSq)) {
    w = T(1) - t2 / T(8) + t2 * t2 / T(384);
    s = T(0.5) - t2 / T(48) + t2 * t2 / T(3840);
  } else {
    const T t = sqrt(t2);
    w = cos(t / T(2));
    s = sin(t / T(2)) / t;
  }
  return Quat<T>(w, s * phi(0), s * phi(1), s * phi(2));
}

/// Log of a unit quaternion, in (-pi, pi]: the rotation vector. Robust near 0 and near pi
/// because it goes through atan2(|v|, w) with the sign of w folded to w >= 0.
template <typename T>
Vec3<T> LogQuat(const Quat<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  Quat<T> q = q_in;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();  // same rotation, angle in [0, pi]
  const Vec3<T> v = q.vec();
  const T n2 = v.squaredNorm();
  T scale;  // phi = scale * v
  if (n2 < T(kSmallAngleSq)) {
    // 2 atan(n / w) / n = (2 / w) (1 - n^2 / (3 w^2) + n^4 / (5 w^4))
    const T w2 = q.w() * q.w();
    scale = T(2) / q.w() * (T(1) - n2 / (T(3) * w2) + n2 * n2 / (T(5) * w2 * w2));
  } else {
    const T n = sqrt(n2);
    scale = T(2) * atan2(n, q.w()) / n;
  }
  return scale * v;
}

/// Quaternion of a rotation matrix (Eigen's branch-on-largest-diagonal method, robust everywhere).
template <typename Derived>
Quat<typename Derived::Scalar> QuatFromMatrix(const Eigen::MatrixBase<Derived>& R) {
  using T = typename Derived::Scalar;
  const Mat3<T> M = R;
  Quat<T> q(M);
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();  // canonical sign: w >= 0
  return q;
}

/// Log of a rotation matrix, in (-pi, pi].
template <typename Derived>
Vec3<typename Derived::Scalar> Log(const Eigen::MatrixBase<Derived>& R) {
  return LogQuat(QuatFromMatrix(R));
}

/// Right Jacobian: Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d).
/// Jr = I - (1 - cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2   (Barfoot Eq. 7.77a with phi ->
/// -phi).
template <typename Derived>
Mat3<typename Derived::Scalar> RightJacobian(const Eigen::MatrixBase<Derived>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  const Mat3<T> K = Hat(phi);
  T a, b;  // (1 - cos t)/t^2 and (t - sin t)/t^3
  if (t2 < T(kSmallAngleSq)) {
    a = T(0.5) - t2 / T(24) + t2 * t2 / T(720);
    b = T(1) / T(6) - t2 / T(120) + t2 * t2 / T(5040);
  } else {
    const T t = sqrt(t2);
    const T sh = sin(t / T(2)) / t;
    a = T(2) * sh * sh;  // (1 - cos t)/t^2 without cancellation
    b = (t - sin(t)) / (t2 * t);
  }
  return Mat3<T>::Identity() - a * K + b * K * K;
}

/// Left Jacobian: Exp(phi + d) ~= Exp(Jl(phi) d) Exp(phi); Jl(phi) = Jr(-phi) = Jr(phi)^T.
/// It is also the integral of Exp(s phi) over s in [0, 1], which the mechanization uses.
template <typename Derived>
Mat3<typename Derived::Scalar> LeftJacobian(const Eigen::MatrixBase<Derived>& phi) {
  return RightJacobian(-phi);
}

/// Inverse right Jacobian: I + 1/2 [phi]x + (1/t^2 - (1 + cos t)/(2 t sin t)) [phi]x^2.
/// Valid for |phi| < 2 pi (singular at 2 pi); at pi it is finite.
template <typename Derived>
Mat3<typename Derived::Scalar> RightJacobianInverse(const Eigen::MatrixBase<Derived>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  const Mat3<T> K = Hat(phi);
  T c;
  if (t2 < T(kSmallAngleSq)) {
    c = T(1) / T(12) + t2 / T(720) + t2 * t2 / T(30240);
  } else {
    const T t = sqrt(t2);
    // (1 + cos t) / (2 t sin t) = cos(t/2) / (2 t sin(t/2)): finite up to and beyond t = pi.
    c = T(1) / t2 - cos(t / T(2)) / (T(2) * t * sin(t / T(2)));
  }
  return Mat3<T>::Identity() + T(0.5) * K + c * K * K;
}

/// Inverse left Jacobian, Jl^-1(phi) = Jr^-1(-phi).
template <typename Derived>
Mat3<typename Derived::Scalar> LeftJacobianInverse(const Eigen::MatrixBase<Derived>& phi) {
  return RightJacobianInverse(-phi);
}

/// Double integral kernel: Gamma2(phi) = int_0^1 (1 - s) Exp(s phi) ds
///   = 1/2 I + (t - sin t)/t^3 [phi]x + (t^2 + 2 cos t - 2)/(2 t^4) [phi]x^2.
/// With a constant body rate w and specific force f over T, the position increment in the
/// start-of-interval body frame is T^2 Gamma2(w T) f (derivation in docs/mechanization.md).
template <typename Derived>
Mat3<typename Derived::Scalar> Gamma2(const Eigen::MatrixBase<Derived>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  const Mat3<T> K = Hat(phi);
  T a, b;
  if (t2 < T(kSmallAngleSq)) {
    a = T(1) / T(6) - t2 / T(120) + t2 * t2 / T(5040);
    b = T(1) / T(24) - t2 / T(720) + t2 * t2 / T(40320);
  } else {
    const T t = sqrt(t2);
    a = (t - sin(t)) / (t2 * t);
    // t^2 + 2 cos t - 2 = (t - 2 sin(t/2)) (t + 2 sin(t/2)): avoids subtracting 2 from 2 cos t.
    const T s2 = T(2) * sin(t / T(2));
    b = (t - s2) * (t + s2) / (T(2) * t2 * t2);
  }
  return T(0.5) * Mat3<T>::Identity() + a * K + b * K * K;
}

/// Left Jacobian and Gamma2 together, sharing the trigonometry (the mechanization needs both
/// every step).
template <typename Derived>
void LeftJacobianAndGamma2(const Eigen::MatrixBase<Derived>& phi,
                           Mat3<typename Derived::Scalar>* Jl, Mat3<typename Derived::Scalar>* G2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T t2 = phi.squaredNorm();
  const Mat3<T> K = Hat(phi);
  const Mat3<T> K2 = K * K;
  T a, b, c, d;  // Jl = I + a K + b K^2, G2 = I/2 + c K + d K^2
  if (t2 < T(kSmallAngleSq)) {
    a = T(0.5) - t2 / T(24) + t2 * t2 / T(720);
    b = T(1) / T(6) - t2 / T(120) + t2 * t2 / T(5040);
    d = T(1) / T(24) - t2 / T(720) + t2 * t2 / T(40320);
  } else {
    const T t = sqrt(t2);
    const T s = sin(t), sh = sin(t / T(2));
    a = T(2) * sh * sh / t2;
    b = (t - s) / (t2 * t);
    const T s2 = T(2) * sh;
    d = (t - s2) * (t + s2) / (T(2) * t2 * t2);
  }
  c = b;  // (t - sin t)/t^3 appears in both
  *Jl = Mat3<T>::Identity() + a * K + b * K2;
  *G2 = T(0.5) * Mat3<T>::Identity() + c * K + d * K2;
}

/// Euler angles of the ZYX (yaw-pitch-roll, aerospace) sequence: R = Rz(yaw) Ry(pitch) Rx(roll).
/// For R = C_nb with n = NED and b = FRD these are the usual heading, pitch and bank angles.
template <typename T>
struct EulerZYX {
  T yaw;    ///< rad, (-pi, pi]
  T pitch;  ///< rad, [-pi/2, pi/2]
  T roll;   ///< rad, (-pi, pi]
};

template <typename T>
Mat3<T> MatrixFromEuler(const T& yaw, const T& pitch, const T& roll) {
  using std::cos;
  using std::sin;
  const T cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch), cr = cos(roll),
          sr = sin(roll);
  Mat3<T> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

/// Gimbal lock (|pitch| within ~1e-7 rad of pi/2): roll and yaw are not separable; roll is set
/// to 0 and the whole rotation about the vertical goes into yaw, so MatrixFromEuler still
/// reproduces R.
template <typename Derived>
EulerZYX<typename Derived::Scalar> EulerFromMatrix(const Eigen::MatrixBase<Derived>& R) {
  using std::atan2;
  using std::sqrt;
  using T = typename Derived::Scalar;
  const T cp = sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  EulerZYX<T> e;
  e.pitch = atan2(-R(2, 0), cp);
  if (cp > T(1e-7)) {
    e.yaw = atan2(R(1, 0), R(0, 0));
    e.roll = atan2(R(2, 1), R(2, 2));
  } else {
    // At pitch = +-pi/2: R(0,1) = -sin(yaw -+ roll) ... with roll = 0 both signs give this.
    e.roll = T(0);
    e.yaw = atan2(-R(0, 1), R(1, 1));
  }
  return e;
}

template <typename T>
Quat<T> QuatFromEuler(const T& yaw, const T& pitch, const T& roll) {
  return QuatFromMatrix(MatrixFromEuler(yaw, pitch, roll));
}

template <typename T>
EulerZYX<T> EulerFromQuat(const Quat<T>& q) {
  return EulerFromMatrix(q.toRotationMatrix());
}

/// Angle wrapped to (-pi, pi] (rad).
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace seanav::so3
