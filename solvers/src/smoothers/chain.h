// Internal to the smoothers (docs/smoothers.md): the voyage as a chain of states, the
// linearization of its factors into a block-tridiagonal information matrix, and the recursions
// that invert it (marginal covariances, the filtering and lag informations).
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/measurement.h"
#include "seanav/core/mechanization.h"
#include "seanav/core/state.h"
#include "seanav/factors/imu_factor.h"
#include "seanav/solvers/eskf.h"
#include "seanav/solvers/smoother.h"

namespace seanav::smoothers {

/// One state of the chain.
struct Node {
  TimeNs t = 0;
  std::vector<std::size_t> measurements;  ///< indices into Setup::meas valid at t
  /// A key state inside a gap of the measurements (or after the last one): in the dense output,
  /// not among the output epochs, which are the measurement epochs as the filters' are.
  bool key = false;
  /// Raw gyro rate and specific force of the IMU row whose interval holds t (the measurement
  /// context's auxiliary inputs; a smoother removes no bias from them).
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();
};

/// What links consecutive states: every smoother asks it for the factor between states k and
/// k + 1 and for the prediction of k + 1. A voyage's is the IMU (MakeSetup's ImuMotion: an
/// ImuFactor over the rows between the states); tests/solvers/smoother_test.cc gives a
/// linear-Gaussian one, against which the smoothers' marginalization and recursions are checked
/// with a hand-written Kalman filter.
class Motion {
 public:
  virtual ~Motion() = default;
  /// The factor on states k and k + 1 (ten blocks, the factors' order: BlockPointers), made with
  /// state k at x_k; if `predicted`, the state k + 1 it predicts from x_k.
  virtual std::unique_ptr<ceres::CostFunction> Factor(std::size_t k, const ImuState& x_k,
                                                      ImuState* predicted) const = 0;
  /// After a solve: re-linearizes `f` (made by Factor) at its first state's estimate x_k where
  /// the motion's policy says so; true if it did.
  virtual bool Relinearize(ceres::CostFunction* f, const ImuState& x_k) const = 0;
  /// `f` (made by Factor, not owned; it must outlive the result) with its information on the
  /// navigation change divided by s >= 1, the biases' kept: the window's re-acquisition lets the
  /// state jump there, as the filter's rule scales its navigation covariance. Null if the motion
  /// has no such part (then the window re-acquires without it).
  virtual std::unique_ptr<ceres::CostFunction> Inflated(const ceres::CostFunction* /*f*/,
                                                        double /*s*/) const {
    return nullptr;
  }
};

/// Everything a smoother derives from the data set before solving.
struct Setup {
  EarthModelOptions earth_options;
  MechanizationOptions mechanization;  ///< of the dense output: default, in earth_options
  std::unique_ptr<EarthModel> earth;
  NominalState x0;     ///< the data set's initial estimate
  ErrorCovariance P0;  ///< and its covariance (filter convention)
  std::vector<std::unique_ptr<MeasurementModel>> models;
  std::vector<ScheduledMeasurement> meas;
  /// The states. nodes[0] (the initial time) holds no measurement: ScheduleMeasurements leaves
  /// out those at or before the initial time.
  std::vector<Node> nodes;
  std::unique_ptr<Motion> motion;  ///< between consecutive nodes
};

/// The chain of a data set, its motion the IMU: ImuFactors over the increments between the
/// states, integrated at the first state's bias estimate (or the data set's initial bias, with
/// imu_bias_at_initial) and re-integrated by the options' policy (BiasMoved). Throws
/// std::invalid_argument for an unusable data set (no IMU rows, a gap in them).
Setup MakeSetup(const Dataset& d, const SmootherOptions& o);

/// The smoothers on a chain (RunWindow, RunBatch and RunCrlb make it from a data set; a test may
/// make its own). `dense`: the data set of the dense output, needed when o.dense_output.
Trajectory WindowOn(const Setup& s, const SmootherOptions& o, const Dataset* dense,
                    WindowReport* report);
/// `start`: initial values by state time; a state without one starts from the motion's
/// prediction from the state before. `start_covariance` (tangent, by state time; may be null):
/// the start's uncertainty, against which the gate (o.gate_probability) first tests each
/// measurement; without it the gate tests only against the batch's own solution.
Trajectory BatchOn(const Setup& s, const SmootherOptions& o,
                   const std::map<TimeNs, ImuState>& start, const Dataset* dense,
                   BatchReport* report,
                   const std::map<TimeNs, Matrix15d>* start_covariance = nullptr);
/// The bounds from the information at `truth` (one state per node, at its time).
Trajectory CrlbOn(const Setup& s, const SmootherOptions& o, const std::vector<NominalState>& truth);

/// The measurements' covariance for a factor: R_gain where the schedule has one (honest noise),
/// else R.
const Eigen::MatrixXd& FactorCovariance(const ScheduledMeasurement& m);

/// The five parameter blocks of one state, in the factors' order: p_w, q_wb (x y z w), v_w, b_g,
/// b_a.
struct StateBlocks {
  double p[3], q[4], v[3], bg[3], ba[3];
  void Set(const ImuState& s);
  ImuState Get() const;
  double* block(int i);
};

/// At most 15 residuals and two states: fixed-capacity storage, no allocation per factor.
inline constexpr int kMaxResiduals = 15;
using ResidualVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxResiduals, 1>;
using FactorJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxResiduals, 2 * kErrorStateDim>;
using FactorGradient = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kErrorStateDim, 1>;

/// A whitened residual and its Jacobian with respect to the tangents of the one or two
/// consecutive states it reads (15 or 30 columns: core's tangent order), under a robust loss
/// with the Triggs correction (Triggs et al. 1999, "Bundle adjustment - a modern synthesis",
/// Sec. 4.3), so that J^T J is the Gauss-Newton Hessian of rho.
struct Linearized {
  ResidualVector r;  ///< the factor's whitened residual
  FactorJacobian J;  ///< corrected: J^T J is the information
  FactorGradient g;  ///< the gradient of 1/2 rho(|r|^2) on the tangents: rho' J_raw^T r
};
/// `params` the 5 or 10 blocks (one or two states). Throws std::runtime_error if the cost
/// function fails, std::logic_error for more than kMaxResiduals residuals.
Linearized Linearize(const ceres::CostFunction& f, const ceres::LossFunction* loss,
                     double const* const* params);

/// The information (Gauss-Newton Hessian) and gradient of a chain's factors, block-tridiagonal:
/// unary[k] from factors on state k alone; a[k], c[k], e[k] the (k,k), (k,k+1) and (k+1,k+1)
/// blocks of the factors between k and k + 1; g the gradient J^T r per state.
struct ChainInformation {
  std::vector<Matrix15d> unary, a, c, e;
  std::vector<Vector15d> g;
  explicit ChainInformation(std::size_t n = 0) { Resize(n); }
  void Resize(std::size_t n);
  std::size_t size() const { return unary.size(); }
  /// Adds a linearized factor on state k (15 columns) or on k and k + 1 (30 columns).
  void Add(std::size_t k, const Linearized& l);
  /// The diagonal block of the whole information at k.
  Matrix15d Diagonal(std::size_t k) const;
};

/// The diagonal blocks of the inverse of the whole information (the marginal covariances), by
/// the block-tridiagonal recursion: forward S_0 = D_0, S_k = D_k - C_{k-1}^T S_{k-1}^-1 C_{k-1};
/// backward Sigma_N = S_N^-1, Sigma_k = S_k^-1 + S_k^-1 C_k Sigma_{k+1} C_k^T S_k^-1 (the block
/// LDL^T of the information and Takahashi's recursion for its inverse; Rauch, Tung and Striebel
/// 1965 in information form). Linear in the number of states. Throws std::runtime_error if a
/// pivot is not positive definite.
std::vector<Matrix15d> Marginals(const ChainInformation& info);
/// The filtering information of every state (its information given the factors up to it):
/// J_0 = U_0, J_{k+1} = U_{k+1} + e_k - c_k^T (J_k + a_k)^-1 c_k (Tichavsky et al. 1998, Eq. 21
/// with D11 = a_k, D12 = c_k, D22 = e_k + U_{k+1}).
std::vector<Matrix15d> FilteringInformation(const ChainInformation& info);
/// The information of state k given the factors up to state n >= k, from J_k (its filtering
/// information): the chain k..n with J_k + a_k at k, eliminated backwards from n.
Matrix15d LagInformation(const ChainInformation& info, const std::vector<Matrix15d>& filtering,
                         std::size_t k, std::size_t n);

/// Inverse of a symmetric positive definite matrix, after scaling it to a unit diagonal. A
/// matrix positive semidefinite to rounding only has its scaled eigenvalues floored at 1e-12 of
/// the largest (counted in FlooredInversions); throws std::runtime_error for a non-finite one or
/// one without any positive direction.
Matrix15d InverseSpd(const Matrix15d& m, const char* what);
/// How many InverseSpd calls of this thread had to floor eigenvalues.
int& FlooredInversions();

/// The robust loss of the options (null for none).
std::unique_ptr<ceres::LossFunction> MakeLoss(const SmootherOptions& o);

/// A state estimate as estimator output with its tangent covariance mapped to the filter's.
EstimateEpoch Output(const EarthModel& earth, const ImuState& s, TimeNs t,
                     const Matrix15d& P_tangent);

/// The Problem options both smoothers use: the caller owns cost functions, losses and manifolds.
ceres::Problem::Options ProblemOptions(bool fast_removal);
/// Levenberg-Marquardt for a start next to the solution (rts, or the prediction and the last
/// solve): a trust region of 1e16 (Ceres' largest), so the first steps are Gauss-Newton's
/// instead of the cautious default (1e4). Ceres damps the Jacobi-scaled normal equations by
/// 1/radius: at 1e12 that still moved a linear chain's one-step solution by 1.7e-7 of its units
/// (tests/solvers/smoother_linear_chain_test.cc), at 1e16 by rounding. The options' function
/// tolerance, the gradient and parameter tolerances far below it; one thread; silent.
ceres::Solver::Options SolverOptions(const SmootherOptions& o, ceres::LinearSolverType solver,
                                     int max_iterations);
/// The re-integration policy (SmootherOptions): true when the bias estimate b has moved from the
/// factor's linearization point by more than the thresholds (infinity norm).
bool BiasMoved(const factors::ImuFactor& f, const ImuBias& b, const SmootherOptions& o);
/// The parameter blocks of a factor on state a (and b), in the factors' order.
std::vector<double*> BlockPointers(StateBlocks* a, StateBlocks* b = nullptr);

}  // namespace seanav::smoothers
