// Internal to seanav::solvers: the chi-square quantile every gate and consistency test uses.
#pragma once

#include <boost/math/distributions/chi_squared.hpp>

namespace seanav::internal {

/// The quantile of the chi-square distribution with `dof` degrees of freedom at probability p.
inline double ChiSquareQuantile(int dof, double p) {
  return boost::math::quantile(boost::math::chi_squared(static_cast<double>(dof)), p);
}

}  // namespace seanav::internal
