// The maths of `window`'s marginalization (docs/smoothers.md): the oldest state out by a Schur
// complement, as a square-root prior on the next state. The window's bookkeeping (which factors,
// removing blocks, the new MarginalizationFactor) stays in window.cc.
#pragma once

#include <Eigen/Core>

#include "seanav/core/error_state.h"

namespace seanav::smoothers {

/// Information and gradient of the linearized factors of the oldest state over (x_0, x_1), in
/// core's tangent order, x_0 first.
using PairInformation = Eigen::Matrix<double, 2 * kErrorStateDim, 2 * kErrorStateDim>;
using PairGradient = Eigen::Matrix<double, 2 * kErrorStateDim, 1>;

/// The prior 1/2 |r0 + J (x_1 (-) x_1,lin)|^2 that x_0's factors leave on x_1.
struct MarginalPrior {
  Eigen::MatrixXd J;   ///< kept x 15 (or the rest): J^T J = H11 - H10 H00^-1 H01
  Eigen::VectorXd r0;  ///< kept: J^T r0 = g1 - H10 H00^-1 g0
};

/// Minimizes the linearized cost over x_0: the Schur complement of H00, its square root by an
/// eigen-decomposition of the diagonally scaled information (metres and rad/s differ by 12
/// orders of magnitude), directions below 1e-12 of the largest eigenvalue dropped (they carry no
/// information). Throws std::runtime_error if H00 is not positive definite.
MarginalPrior MarginalizeFirst(const PairInformation& H, const PairGradient& g);

/// The same for any sizes (the window with calibration blocks: x_0 out of (x_0, x_1, c), the
/// prior left on [x_1; c]): the first n0 tangent elements of H (square) and g eliminated, the
/// prior's J over the rest.
MarginalPrior MarginalizeFirst(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n0);

}  // namespace seanav::smoothers
