// Forward-mode automatic differentiation for core, without Ceres: a dual number carrying a value
// and N partial derivatives, usable as an Eigen scalar. It lets the filter differentiate a
// measurement model's one templated h(x) (core/measurement.h); the Ceres factors instantiate the
// same templates with ceres::Jet. tests/core/dual_test.cc checks every function here against
// ceres::Jet and central differences.
//
// Rules (first-order Taylor arithmetic, e.g. Griewank & Walther, "Evaluating Derivatives",
// 2nd ed. (2008), Sec. 3.1): for x = a + v e,  f(x) = f(a) + f'(a) v e. Comparisons compare the
// values, so branches (small-angle series, angle wrapping) follow the value as for doubles.
// Like ceres::Jet, construction from a double is explicit: T(0.5), not 0.5, in templated code.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace seanav {

template <int N>
struct Dual {
  using Grad = Eigen::Matrix<double, N, 1>;
  double a = 0.0;         ///< value
  Grad v = Grad::Zero();  ///< partial derivatives

  Dual() = default;
  explicit Dual(double value) : a(value) {}
  /// The k-th independent variable with value `value` (partial 1 in slot k).
  Dual(double value, int k) : a(value) { v(k) = 1.0; }
  Dual(double value, const Grad& grad) : a(value), v(grad) {}

  Dual& operator+=(const Dual& y) {
    a += y.a;
    v += y.v;
    return *this;
  }
  Dual& operator-=(const Dual& y) {
    a -= y.a;
    v -= y.v;
    return *this;
  }
  Dual& operator*=(const Dual& y) {
    v = v * y.a + y.v * a;
    a *= y.a;
    return *this;
  }
  Dual& operator/=(const Dual& y) {
    const double inv = 1.0 / y.a;
    a *= inv;
    v = (v - a * y.v) * inv;
    return *this;
  }
  Dual& operator+=(double y) {
    a += y;
    return *this;
  }
  Dual& operator-=(double y) {
    a -= y;
    return *this;
  }
  Dual& operator*=(double y) {
    a *= y;
    v *= y;
    return *this;
  }
  Dual& operator/=(double y) {
    const double inv = 1.0 / y;
    a *= inv;
    v *= inv;
    return *this;
  }
};

// Arithmetic.
template <int N>
Dual<N> operator+(const Dual<N>& x) {
  return x;
}
template <int N>
Dual<N> operator-(const Dual<N>& x) {
  return Dual<N>(-x.a, -x.v);
}
template <int N>
Dual<N> operator+(Dual<N> x, const Dual<N>& y) {
  return x += y;
}
template <int N>
Dual<N> operator-(Dual<N> x, const Dual<N>& y) {
  return x -= y;
}
template <int N>
Dual<N> operator*(Dual<N> x, const Dual<N>& y) {
  return x *= y;
}
template <int N>
Dual<N> operator/(Dual<N> x, const Dual<N>& y) {
  return x /= y;
}
template <int N>
Dual<N> operator+(Dual<N> x, double y) {
  return x += y;
}
template <int N>
Dual<N> operator+(double y, Dual<N> x) {
  return x += y;
}
template <int N>
Dual<N> operator-(Dual<N> x, double y) {
  return x -= y;
}
template <int N>
Dual<N> operator-(double y, const Dual<N>& x) {
  return Dual<N>(y - x.a, -x.v);
}
template <int N>
Dual<N> operator*(Dual<N> x, double y) {
  return x *= y;
}
template <int N>
Dual<N> operator*(double y, Dual<N> x) {
  return x *= y;
}
template <int N>
Dual<N> operator/(Dual<N> x, double y) {
  return x /= y;
}
template <int N>
Dual<N> operator/(double y, const Dual<N>& x) {
  const double inv = 1.0 / x.a;
  return Dual<N>(y * inv, (-y * inv * inv) * x.v);
}

// Comparisons (of the values).
#define SEANAV_DUAL_COMPARISON(op)                       \
  template <int N>                                       \
  bool operator op(const Dual<N>& x, const Dual<N>& y) { \
    return x.a op y.a;                                   \
  }                                                      \
  template <int N>                                       \
  bool operator op(const Dual<N>& x, double y) {         \
    return x.a op y;                                     \
  }                                                      \
  template <int N>                                       \
  bool operator op(double x, const Dual<N>& y) {         \
    return x op y.a;                                     \
  }
SEANAV_DUAL_COMPARISON(<)
SEANAV_DUAL_COMPARISON(<=)
SEANAV_DUAL_COMPARISON(>)
SEANAV_DUAL_COMPARISON(>=)
SEANAV_DUAL_COMPARISON(==)
SEANAV_DUAL_COMPARISON(!=)
#undef SEANAV_DUAL_COMPARISON

// Functions: f(a), f'(a) v. Found by argument-dependent lookup, as the templated maths calls
// them after `using std::sin;` and Eigen's numext does the same.
template <int N>
Dual<N> sqrt(const Dual<N>& x) {
  const double s = std::sqrt(x.a);
  return Dual<N>(s, (0.5 / s) * x.v);
}
template <int N>
Dual<N> sin(const Dual<N>& x) {
  return Dual<N>(std::sin(x.a), std::cos(x.a) * x.v);
}
template <int N>
Dual<N> cos(const Dual<N>& x) {
  return Dual<N>(std::cos(x.a), -std::sin(x.a) * x.v);
}
template <int N>
Dual<N> tan(const Dual<N>& x) {
  const double t = std::tan(x.a);
  return Dual<N>(t, (1.0 + t * t) * x.v);
}
template <int N>
Dual<N> asin(const Dual<N>& x) {
  return Dual<N>(std::asin(x.a), (1.0 / std::sqrt(1.0 - x.a * x.a)) * x.v);
}
template <int N>
Dual<N> acos(const Dual<N>& x) {
  return Dual<N>(std::acos(x.a), (-1.0 / std::sqrt(1.0 - x.a * x.a)) * x.v);
}
template <int N>
Dual<N> atan(const Dual<N>& x) {
  return Dual<N>(std::atan(x.a), (1.0 / (1.0 + x.a * x.a)) * x.v);
}
/// d atan2(y, x) = (x dy - y dx) / (x^2 + y^2).
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  const double r2 = x.a * x.a + y.a * y.a;
  return Dual<N>(std::atan2(y.a, x.a), (x.a / r2) * y.v - (y.a / r2) * x.v);
}
template <int N>
Dual<N> exp(const Dual<N>& x) {
  const double e = std::exp(x.a);
  return Dual<N>(e, e * x.v);
}
template <int N>
Dual<N> log(const Dual<N>& x) {
  return Dual<N>(std::log(x.a), (1.0 / x.a) * x.v);
}
/// |x|; at x = 0 the derivative of the positive side, as ceres::Jet.
template <int N>
Dual<N> abs(const Dual<N>& x) {
  return x.a < 0.0 ? -x : x;
}
template <int N>
Dual<N> fabs(const Dual<N>& x) {
  return abs(x);
}
/// x^p for a constant exponent.
template <int N>
Dual<N> pow(const Dual<N>& x, double p) {
  return Dual<N>(std::pow(x.a, p), (p * std::pow(x.a, p - 1.0)) * x.v);
}
template <int N>
Dual<N> hypot(const Dual<N>& x, const Dual<N>& y) {
  return sqrt(x * x + y * y);
}
/// Piecewise constant: value rounded, no derivative.
template <int N>
Dual<N> floor(const Dual<N>& x) {
  return Dual<N>(std::floor(x.a));
}
template <int N>
Dual<N> ceil(const Dual<N>& x) {
  return Dual<N>(std::ceil(x.a));
}
template <int N>
bool isfinite(const Dual<N>& x) {
  return std::isfinite(x.a) && x.v.allFinite();
}
template <int N>
bool isnan(const Dual<N>& x) {
  return std::isnan(x.a) || x.v.hasNaN();
}

/// The value of a double or a Dual (for code that needs the number itself, e.g. a threshold).
inline double ValueOf(double x) { return x; }
template <int N>
double ValueOf(const Dual<N>& x) {
  return x.a;
}

}  // namespace seanav

namespace Eigen {

template <int N>
struct NumTraits<seanav::Dual<N>> {
  using Real = seanav::Dual<N>;
  using NonInteger = seanav::Dual<N>;
  using Nested = seanav::Dual<N>;
  using Literal = seanav::Dual<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1 + N,
    MulCost = 1 + 2 * N,
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};

// Dual op double inside Eigen expressions (a Matrix<Dual> times a double scalar).
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<seanav::Dual<N>, double, BinaryOp> {
  using ReturnType = seanav::Dual<N>;
};
template <int N, typename BinaryOp>
struct ScalarBinaryOpTraits<double, seanav::Dual<N>, BinaryOp> {
  using ReturnType = seanav::Dual<N>;
};

}  // namespace Eigen
