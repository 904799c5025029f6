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
#include "seanav/core/state_layout.h"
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
  /// The same of the row before (the first row's at the start): where a calibrated measurement
  /// factor takes its rates' Jacobian (factors::CalibratedMeasurementFactor).
  Eigen::Vector3d w_ib_b_before = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_b_before = Eigen::Vector3d::Zero();
  /// The interval (s) of the row whose rates w_ib_b, f_b are: their white noise is the density
  /// squared over it (NodeContext).
  double rate_dt = 0.0;
  /// The raw rates' mean over the rows of the kSmootherRateSpan centred on t, the row that holds
  /// t left out (rad/s, m/s^2; that row's if there are no others): the regressors of the time
  /// offset and the lever arm (core/measurement_calibration.h). Zero unless the layout has one
  /// of those blocks (nothing else reads them).
  Eigen::Vector3d w_ib_b_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_b_mean = Eigen::Vector3d::Zero();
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
  /// Calibration elements the factors read (Setup::layout's after the 15); 0: none, and the
  /// factors are Factor's ten blocks.
  virtual int calibration_size() const { return 0; }
  /// With calibration elements: the factor (the ten blocks, then one of calibration_size()
  /// elements: factors::ImuCalibrationFactor) made at x_k and the calibration c, and the state
  /// k + 1 it predicts from them. Without, Factor's. Throws std::logic_error for a c of the wrong
  /// size.
  virtual std::unique_ptr<ceres::CostFunction> CalibratedFactor(std::size_t k, const ImuState& x_k,
                                                                const Eigen::VectorXd& c,
                                                                ImuState* predicted) const;
  /// Relinearize's with the calibration estimate c (calibration_size() elements).
  virtual bool RelinearizeCalibrated(ceres::CostFunction* f, const ImuState& x_k,
                                     const Eigen::VectorXd& c) const;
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
  /// The state the options ask for (LayoutOf): the 15, then static calibration blocks (one
  /// parameter block of their elements for the whole chain, `batch`'s), read by the motion's
  /// factors; calibration_sigma their prior 1-sigma (CalibrationPrior), zero mean.
  StateLayout layout;
  Eigen::VectorXd calibration_sigma;
  /// The data set's white-noise densities (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)): the noise of the
  /// nodes' rates in the measurement contexts.
  double gyro_noise = 0.0, accel_noise = 0.0;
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
/// `start_calibration`: the calibration's initial value (Setup::layout's elements after the 15),
/// else zero.
Trajectory BatchOn(const Setup& s, const SmootherOptions& o,
                   const std::map<TimeNs, ImuState>& start, const Dataset* dense,
                   BatchReport* report,
                   const std::map<TimeNs, Matrix15d>* start_covariance = nullptr,
                   const Eigen::VectorXd* start_calibration = nullptr);
/// The bounds from the information at `truth` (one state per node, at its time).
Trajectory CrlbOn(const Setup& s, const SmootherOptions& o, const std::vector<NominalState>& truth);

/// The measurements' covariance for a factor: R_gain where the schedule has one (honest noise),
/// else R.
const Eigen::MatrixXd& FactorCovariance(const ScheduledMeasurement& m);

/// The context of node k's measurements at state x: the node's raw rates and their white noise
/// (SetInputNoise with the setup's densities over the node's row interval).
MeasurementContext NodeContext(const Setup& s, std::size_t k, const ImuState& x);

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
  /// A factor that also reads the chain's calibration block (an 11th parameter block after two
  /// states): its Jacobian columns, corrected as J, and gradient; empty otherwise.
  Eigen::MatrixXd Jc;
  Eigen::VectorXd gc;
};
/// `params` the 5 or 10 blocks (one or two states), or 6 or 11 (one or two states and the
/// calibration block). Throws std::runtime_error if the cost function fails, std::logic_error for
/// more than kMaxResiduals residuals.
Linearized Linearize(const ceres::CostFunction& f, const ceres::LossFunction* loss,
                     double const* const* params);

/// The information (Gauss-Newton Hessian) and gradient of a chain's factors, block-tridiagonal:
/// unary[k] from factors on state k alone; a[k], c[k], e[k] the (k,k), (k,k+1) and (k+1,k+1)
/// blocks of the factors between k and k + 1; g the gradient J^T r per state.
///
/// With m static calibration elements the information is bordered (an arrowhead): b[k] the
/// (k, c) block (15 x m) and cc the (c, c) block (m x m), gc the calibration's gradient.
/// `ordered` (crlb's filtering and lag bounds) also keeps who gave them: b_link[k] the part of
/// b[k] from the factor between k and k + 1, and cc_own[k] the part of cc from the factors whose
/// last state is k (a unary one on k, the one between k - 1 and k; a prior on the calibration
/// alone counts at 0): m x m per state.
struct ChainInformation {
  using Border = Eigen::Matrix<double, kErrorStateDim, Eigen::Dynamic>;
  std::vector<Matrix15d> unary, a, c, e;
  std::vector<Vector15d> g;
  std::vector<Border> b;
  Eigen::MatrixXd cc;
  Eigen::VectorXd gc;
  std::vector<Border> b_link;
  std::vector<Eigen::MatrixXd> cc_own;
  explicit ChainInformation(std::size_t n = 0, int m = 0, bool ordered = false) {
    Resize(n, m, ordered);
  }
  void Resize(std::size_t n, int m = 0, bool ordered = false);
  std::size_t size() const { return unary.size(); }
  int calibration_size() const { return static_cast<int>(cc.rows()); }
  bool ordered() const { return !cc_own.empty(); }
  /// Adds a linearized factor on state k (15 columns) or on k and k + 1 (30 columns), with the
  /// calibration's columns if it has them.
  void Add(std::size_t k, const Linearized& l);
  /// Adds a prior's information on the calibration alone.
  void AddCalibration(const Eigen::MatrixXd& information) {
    cc += information;
    if (ordered()) cc_own[0] += information;
  }
  /// The diagonal block of the whole information at k.
  Matrix15d Diagonal(std::size_t k) const;
};

/// The diagonal blocks of the inverse of the whole information (the marginal covariances), by
/// the block-tridiagonal recursion: forward S_0 = D_0, S_k = D_k - C_{k-1}^T S_{k-1}^-1 C_{k-1};
/// backward Sigma_N = S_N^-1, Sigma_k = S_k^-1 + S_k^-1 C_k Sigma_{k+1} C_k^T S_k^-1 (the block
/// LDL^T of the information and Takahashi's recursion for its inverse; Rauch, Tung and Striebel
/// 1965 in information form). Linear in the number of states. Throws std::runtime_error if a
/// pivot is not positive definite.
///
/// With calibration elements (the bordered information [T B; B^T C], T the chain's), the
/// states' marginals gain X_k Sigma_cc X_k^T, where X = T^-1 B (by the same factorization:
/// Y_k = B_k - C_{k-1}^T S_{k-1}^-1 Y_{k-1} forward, X_k = S_k^-1 (Y_k - C_k X_{k+1}) backward)
/// and Sigma_cc = (C - B^T X)^-1 the calibration's marginal (the block inverse by the Schur
/// complement of T); cov(x_k, c) = -X_k Sigma_cc. Linear in the states, O(m^2) per state.
struct CalibrationMarginals {
  Eigen::MatrixXd P;                            ///< m x m
  std::vector<ChainInformation::Border> cross;  ///< per state: cov(x_k, c), 15 x m
};
std::vector<Matrix15d> Marginals(const ChainInformation& info,
                                 CalibrationMarginals* calibration = nullptr);
/// The filtering information of every state (its information given the factors up to it):
/// J_0 = U_0, J_{k+1} = U_{k+1} + e_k - c_k^T (J_k + a_k)^-1 c_k (Tichavsky et al. 1998, Eq. 21
/// with D11 = a_k, D12 = c_k, D22 = e_k + U_{k+1}).
std::vector<Matrix15d> FilteringInformation(const ChainInformation& info);
/// The information of state k given the factors up to state n >= k, from J_k (its filtering
/// information): the chain k..n with J_k + a_k at k, eliminated backwards from n.
Matrix15d LagInformation(const ChainInformation& info, const std::vector<Matrix15d>& filtering,
                         std::size_t k, std::size_t n);

/// With calibration elements (an `ordered` ChainInformation): the filtering information of
/// [x_k; c] (15 + m square) given the factors up to state k. The recursion of
/// FilteringInformation with the calibration carried along: at each link the joint information
/// of (x_k, x_{k+1}, c), x_k eliminated (its Schur complement). Throws std::logic_error for an
/// information that is not ordered or has no calibration.
std::vector<Eigen::MatrixXd> AugmentedFilteringInformation(const ChainInformation& info);
/// The information of [x_k; c] given the factors up to state n >= k, from the augmented
/// filtering information: the states k + 1..n eliminated backwards from n.
Eigen::MatrixXd AugmentedLagInformation(const ChainInformation& info,
                                        const std::vector<Eigen::MatrixXd>& filtering,
                                        std::size_t k, std::size_t n);
/// InverseSpd for any size (scaled to a unit diagonal; throws std::runtime_error if the scaled
/// matrix is not positive definite).
Eigen::MatrixXd InverseSpdX(const Eigen::MatrixXd& m, const char* what);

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
/// With calibration elements c (Setup::layout's after the 15): P_tangent over [x; c] (15 + m
/// square), the states' block and the cross-covariance mapped to the filter's convention as
/// Output maps them, the calibration's as it is.
EstimateEpoch OutputCalibrated(const EarthModel& earth, const ImuState& s, TimeNs t,
                               const Eigen::MatrixXd& P_tangent, const Eigen::VectorXd& c);
/// The same from its blocks: the states' (tangent), cov(x, c) (tangent, 15 x m) and c's.
EstimateEpoch OutputCalibrated(const EarthModel& earth, const ImuState& s, TimeNs t,
                               const Matrix15d& P_xx, const Eigen::MatrixXd& P_xc,
                               const Eigen::MatrixXd& P_cc, const Eigen::VectorXd& c);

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
/// The re-integration policy (SmootherOptions): true when the bias estimate b has moved from a
/// factor's linearization bias lin by more than the thresholds (infinity norm).
bool BiasMoved(const ImuBias& lin, const ImuBias& b, const SmootherOptions& o);
/// The parameter blocks of a factor on state a (and b), in the factors' order.
std::vector<double*> BlockPointers(StateBlocks* a, StateBlocks* b = nullptr);

}  // namespace seanav::smoothers
