// Shared test helpers: one central-difference Jacobian on any manifold, and matrix comparisons
// that print both matrices when they differ (so a failing Jacobian test shows what is wrong).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>

namespace seanav::test {

/// Central-difference Jacobian of f at tangent point 0: column i = (f(+h e_i) - f(-h e_i)) / 2h.
/// Put the manifold into f: to differentiate y = g(R) with respect to a right perturbation of R,
/// pass f(d) = Log(g(R)^T g(R Exp(d))) (or a plain difference for vector outputs). Truncation
/// error is O(h^2 f'''); h = 1e-6 gives about 1e-9 on well-scaled functions.
inline Eigen::MatrixXd NumericalJacobian(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, int input_dim,
    double h = 1e-6) {
  const Eigen::VectorXd f0 = f(Eigen::VectorXd::Zero(input_dim));
  Eigen::MatrixXd J(f0.size(), input_dim);
  for (int i = 0; i < input_dim; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(input_dim);
    d(i) = h;
    const Eigen::VectorXd fp = f(d);
    d(i) = -h;
    const Eigen::VectorXd fm = f(d);
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

inline std::string Print(const Eigen::MatrixXd& M) {
  std::ostringstream os;
  os << M;
  return os.str();
}

/// |a - b|_max <= abs_tol + rel_tol * |b|_max, printing both matrices and their difference if not.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double abs_tol, double rel_tol = 0.0) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  const double err = (a - b).cwiseAbs().maxCoeff();
  const double tol = abs_tol + rel_tol * b.cwiseAbs().maxCoeff();
  if (err <= tol && std::isfinite(err)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na =\n"
                                       << Print(a) << "\nb =\n"
                                       << Print(b) << "\na - b =\n"
                                       << Print(a - b);
}

/// A seeded engine for random trials; std::mt19937_64 output is specified by the standard, and
/// the helpers below use only it (not std::*_distribution, whose output varies by library).
class Random {
 public:
  explicit Random(std::uint64_t seed) : eng_(seed) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(eng_() >> 11) * 0x1.0p-53);
  }
  Eigen::Vector3d UniformVec3(double lo, double hi) {
    return Eigen::Vector3d(Uniform(lo, hi), Uniform(lo, hi), Uniform(lo, hi));
  }
  /// Uniformly distributed unit vector.
  Eigen::Vector3d UnitVec3() {
    for (;;) {
      const Eigen::Vector3d v = UniformVec3(-1, 1);
      const double n = v.norm();
      if (n > 1e-3 && n <= 1.0) return v / n;
    }
  }
  /// Standard normal N(0, 1) by the Box-Muller transform of two uniforms (Box & Muller, Ann.
  /// Math. Stat. 29(2), 1958), using only this engine.
  double Normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform(0.0, 1.0);  // in (0, 1]
    const double u2 = Uniform(0.0, 1.0);
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  std::mt19937_64& engine() { return eng_; }

 private:
  std::mt19937_64 eng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace seanav::test
