// `batch`: the whole voyage as one problem (docs/smoothers.md).
#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "../chi_square.h"
#include "../dense_output.h"
#include "chain.h"
#include "seanav/factors/calibrated_measurement_factor.h"
#include "seanav/factors/measurement_factor.h"
#include "seanav/factors/prior_factor.h"
#include "seanav/factors/so3_manifold.h"
#include "seanav/solvers/estimator.h"

namespace seanav {
namespace {

using smoothers::Linearized;
using smoothers::StateBlocks;

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The rts estimate at each of its epochs, by time, and its covariance in the smoother's tangent;
// with calibration blocks, rts estimates them too and *calibration is its last epoch's estimate
// (a random constant's smoothed estimate is the same at every epoch).
std::map<TimeNs, ImuState> RtsStart(const Dataset& d, const SmootherOptions& o,
                                    const EarthModel& earth,
                                    std::map<TimeNs, Matrix15d>* covariance,
                                    Eigen::VectorXd* calibration) {
  const auto text = [](bool b) { return std::string(b ? "true" : "false"); };
  OptionValues values = {{"use_position", text(o.use_position)},
                         {"use_velocity", text(o.use_velocity)},
                         {"use_lever_arm", text(o.use_lever_arm)},
                         {"unmodelled_noise", text(o.unmodelled_noise)}};
  // The same aiding rows as the batch's own (solvers/aiding.h).
  AidingOptions aiding = o.aiding;
  OptionTable table;
  BindAidingOptions(&aiding, &table);
  for (const auto& kv : table.Values()) values.push_back(kv);
  // The same kinds, and the same calibration blocks and priors (CommonOptions' own text).
  CommonOptions common = o;
  OptionTable ct;
  BindCommonOptions(&common, &ct);
  for (const auto& kv : ct.Values())
    if (kv.first == "use" || (!o.calibration.empty() && kv.first.rfind("calibration", 0) == 0))
      values.push_back(kv);
  const Trajectory rts = MakeEstimator("rts", values)->Run(d);
  if (!o.calibration.empty() && !rts.epochs.empty()) *calibration = rts.epochs.back().calibration;
  std::map<TimeNs, ImuState> out;
  for (const EstimateEpoch& e : rts.epochs) {
    const NominalState x = FromEstimate(earth, e);
    out[e.t] = ToImuState(earth, x);
    if (e.has_covariance) (*covariance)[e.t] = FilterCovarianceToTangent(earth, x, e.P);
  }
  return out;
}

struct Factor {
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;
  std::size_t node = 0;
  bool two = false;  ///< on node and node + 1: the motion's
  int meas = -1;     ///< a measurement's: its index in the schedule
  MeasurementContext ctx;
  Eigen::MatrixXd R_in;  ///< a measurement's: the noise its context's rates add (NodeContext)
  bool active = true;    ///< in the problem (a measurement the gate refused is not)
};

}  // namespace

Trajectory RunBatch(const Dataset& d, const SmootherOptions& o, BatchReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  const smoothers::Setup s = smoothers::MakeSetup(d, o);
  std::map<TimeNs, Matrix15d> start_cov;
  Eigen::VectorXd start_cal;
  const auto t1 = std::chrono::steady_clock::now();
  const std::map<TimeNs, ImuState> start = RtsStart(d, o, *s.earth, &start_cov, &start_cal);
  const auto t2 = std::chrono::steady_clock::now();
  BatchReport rep;
  Trajectory t = smoothers::BatchOn(s, o, start, &d, &rep, &start_cov,
                                    start_cal.size() ? &start_cal : nullptr);
  rep.start_seconds = Seconds(t1, t2);
  rep.setup_seconds += Seconds(t0, t1);
  if (report) *report = rep;
  return t;
}

namespace smoothers {

Trajectory BatchOn(const Setup& s, const SmootherOptions& o,
                   const std::map<TimeNs, ImuState>& start, const Dataset* dense,
                   BatchReport* report, const std::map<TimeNs, Matrix15d>* start_covariance,
                   const Eigen::VectorXd* start_calibration) {
  if (o.dense_output && !dense) throw std::logic_error("batch: dense output without its data set");
  const auto t_rts = std::chrono::steady_clock::now();
  const EarthModel& earth = *s.earth;
  const std::size_t n = s.nodes.size();
  // The static calibration (Setup::layout's elements after the 15): one parameter block for the
  // voyage, read by every IMU factor, from the start's estimate (else zero) with a zero-mean
  // prior of the setup's sigmas.
  const int m = s.motion->calibration_size();
  if (m != s.layout.dim() - kErrorStateDim || s.calibration_sigma.size() != m)
    throw std::logic_error("batch: the setup's calibration does not match its motion");
  Eigen::VectorXd cal = Eigen::VectorXd::Zero(m);
  if (start_calibration && start_calibration->size() == m) cal = *start_calibration;

  // Initial values: the start where it has the state, the motion's prediction from the state
  // before elsewhere.
  std::vector<StateBlocks> x(n);
  std::vector<Factor> factors;
  {
    const auto it = start.find(s.nodes[0].t);
    x[0].Set(it != start.end() ? it->second : ToImuState(earth, s.x0));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      ImuState predicted;
      Factor f;
      f.cost = m > 0 ? s.motion->CalibratedFactor(k - 1, x[k - 1].Get(), cal, &predicted)
                     : s.motion->Factor(k - 1, x[k - 1].Get(), &predicted);
      const auto it = start.find(s.nodes[k].t);
      x[k].Set(it != start.end() ? it->second : predicted);
      f.node = k - 1;
      f.two = true;
      factors.push_back(std::move(f));
    }
    const ImuState sk = x[k].Get();
    for (std::size_t i : s.nodes[k].measurements) {
      const ScheduledMeasurement& sm = s.meas[i];
      Measurement z = sm.m;
      Factor f;
      f.ctx = smoothers::NodeContext(s, k, sk);
      f.R_in = InputNoiseCovariance(*sm.model, sk, f.ctx, sm.m.z);
      z.R = smoothers::FactorCovariance(sm) + f.R_in;
      if (m > 0) {
        f.cost.reset(factors::CalibratedMeasurementFactor::Create(
            sm.model, z, f.ctx, s.layout, s.nodes[k].w_ib_b_before, s.nodes[k].f_b_before,
            !sm.aiding, &s.nodes[k].w_ib_b_mean, &s.nodes[k].f_b_mean));
      } else {
        f.cost.reset(factors::MeasurementFactor::Create(sm.model, z, f.ctx));
      }
      f.loss = smoothers::MakeLoss(o);
      f.node = k;
      f.meas = static_cast<int>(i);
      factors.push_back(std::move(f));
    }
  }
  {
    Factor f;
    f.cost.reset(factors::PriorFactor::Create(ToImuState(earth, s.x0),
                                              FilterCovarianceToTangent(earth, s.x0, s.P0)));
    f.node = 0;
    factors.push_back(std::move(f));
  }
  // The calibration's prior: A (c - 0), A = diag(1 / sigma).
  const Eigen::MatrixXd cal_sqrt_info = s.calibration_sigma.cwiseInverse().asDiagonal();
  std::unique_ptr<ceres::CostFunction> cal_prior;
  if (m > 0)
    cal_prior = std::make_unique<ceres::NormalPrior>(cal_sqrt_info, Eigen::VectorXd::Zero(m));

  // The gate (SmootherOptions::gate_probability; docs/smoothers.md, "batch"): a measurement is
  // refused when it is an outlier against the estimate, y^T (R + H P H^T)^-1 y above the
  // chi-square quantile with its dof, y = z (-) h at the state, H its tangent Jacobian, R its
  // own covariance (the filter's gate, which keeps R where the gain takes R_gain). First against
  // the rts start and its covariance, then against the batch's own solution and marginals; where
  // that changes what is refused, the batch solves again (at most kGateRounds times).
  const double gate_p = o.gate_probability;
  const auto nis_at = [&](const Factor& f, const Matrix15d& P) {
    const ScheduledMeasurement& sm = s.meas[static_cast<std::size_t>(f.meas)];
    Eigen::MatrixXd H;
    const ImuState xk = x[f.node].Get();
    // With calibration blocks, as the factor sees it (the rates corrected, the lever arm and the
    // time offset applied).
    const Eigen::VectorXd y =
        m > 0 ? static_cast<const factors::CalibratedMeasurementFactor*>(f.cost.get())
                    ->Innovation(xk, cal, &H)
              : sm.model->Innovation(xk, f.ctx, sm.m.z, &H);
    const Eigen::MatrixXd S = sm.m.R + f.R_in + H * P * H.transpose();
    return y.dot(S.ldlt().solve(y));
  };
  const auto gate_of = [&](const Factor& f) {
    return internal::ChiSquareQuantile(
        static_cast<int>(s.meas[static_cast<std::size_t>(f.meas)].model->dim()), gate_p);
  };
  int refused_start = 0;
  if (gate_p > 0.0 && start_covariance)
    for (Factor& f : factors) {
      if (f.meas < 0) continue;
      const auto it = start_covariance->find(s.nodes[f.node].t);
      if (it == start_covariance->end()) continue;
      f.active = !(nis_at(f, it->second) > gate_of(f));
      refused_start += !f.active;
    }

  factors::RightQuaternionManifold quaternion;
  const auto blocks_of = [&](const Factor& f) {
    std::vector<double*> p = smoothers::BlockPointers(&x[f.node], f.two ? &x[f.node + 1] : nullptr);
    if (m > 0 && (f.two || f.meas >= 0)) p.push_back(cal.data());  // not the state prior
    return p;
  };
  const auto make_problem = [&](int* num_residuals) {
    auto problem = std::make_unique<ceres::Problem>(smoothers::ProblemOptions(false));
    for (StateBlocks& b : x) {
      problem->AddParameterBlock(b.p, 3);
      problem->AddParameterBlock(b.q, 4, &quaternion);
      problem->AddParameterBlock(b.v, 3);
      problem->AddParameterBlock(b.bg, 3);
      problem->AddParameterBlock(b.ba, 3);
    }
    *num_residuals = 0;
    if (m > 0) {
      problem->AddParameterBlock(cal.data(), m);
      problem->AddResidualBlock(cal_prior.get(), nullptr, cal.data());
      *num_residuals += m;
    }
    for (const Factor& f : factors) {
      if (!f.active) continue;
      problem->AddResidualBlock(f.cost.get(), f.loss.get(), blocks_of(f));
      *num_residuals += f.cost->num_residuals();
    }
    return problem;
  };
  BatchReport rep;
  int num_residuals = 0;
  std::unique_ptr<ceres::Problem> problem = make_problem(&num_residuals);

  const auto t_setup = std::chrono::steady_clock::now();
  const ceres::Solver::Options so =
      smoothers::SolverOptions(o, ceres::SPARSE_NORMAL_CHOLESKY, o.batch_iterations);
  rep.num_tangent_parameters = static_cast<int>(kErrorStateDim * n) + m;
  Trajectory t;
  t.estimator = "batch";
  // Relinearization policy (SmootherOptions): after a solve, every IMU factor whose first
  // state's bias left the thresholds is re-integrated at it, and the problem solved again.
  constexpr int kRounds = 10;
  bool first_solve = true;
  const auto solve = [&] {
    for (int round = 0; round < kRounds; ++round) {
      ceres::Solver::Summary summary;
      ceres::Solve(so, problem.get(), &summary);
      if (first_solve) rep.initial_cost = summary.initial_cost;
      first_solve = false;
      rep.iterations += static_cast<int>(summary.iterations.size()) - 1;
      rep.final_cost = summary.final_cost;
      rep.usable = summary.IsSolutionUsable();
      if (!rep.usable) {
        t.log.push_back("t = " + FormatTime(s.nodes[0].t) + " s: batch solve unusable (" +
                        summary.message + ")");
        return;
      }
      if (round + 1 == kRounds) return;  // the last action is a solve
      int moved = 0;
      for (Factor& f : factors)
        if (f.two && (m > 0 ? s.motion->RelinearizeCalibrated(f.cost.get(), x[f.node].Get(), cal)
                            : s.motion->Relinearize(f.cost.get(), x[f.node].Get())))
          ++moved;
      rep.relinearizations += moved;
      if (moved == 0) return;
    }
  };
  // Marginal covariances from the information at the solution (the factors in the problem).
  smoothers::CalibrationMarginals cal_marginals;
  const auto marginals = [&] {
    smoothers::ChainInformation info(n, m);
    for (const Factor& f : factors) {
      if (!f.active) continue;
      const std::vector<double*> p = blocks_of(f);
      info.Add(f.node, smoothers::Linearize(*f.cost, f.loss.get(), p.data()));
    }
    if (m > 0) info.AddCalibration(cal_sqrt_info.transpose() * cal_sqrt_info);
    return smoothers::Marginals(info, &cal_marginals);
  };
  solve();
  auto t_solved = std::chrono::steady_clock::now();
  std::vector<Matrix15d> sigma = marginals();
  constexpr int kGateRounds = 3;
  int refused_after = 0, readmitted = 0;
  for (int round = 0; gate_p > 0.0 && rep.usable && round < kGateRounds; ++round) {
    int changed = 0;
    for (Factor& f : factors) {
      if (f.meas < 0) continue;
      const bool keep = !(nis_at(f, sigma[f.node]) > gate_of(f));
      if (keep == f.active) continue;
      ++changed;
      (keep ? readmitted : refused_after) += 1;
      f.active = keep;
    }
    if (changed == 0) break;
    problem = make_problem(&num_residuals);
    solve();
    t_solved = std::chrono::steady_clock::now();
    sigma = marginals();
  }
  rep.num_residuals = num_residuals;
  int measurements = 0, refused = 0;
  for (const Factor& f : factors)
    if (f.meas >= 0) {
      ++measurements;
      refused += !f.active;
    }
  rep.refused = refused;
  std::vector<NominalState> xs(n);
  t.layout = s.layout;
  for (std::size_t k = 0; k < n; ++k) {
    xs[k] = ToNominalState(earth, x[k].Get(), s.nodes[k].t);
    if (s.nodes[k].key) continue;
    if (m == 0) {
      t.epochs.push_back(smoothers::Output(earth, x[k].Get(), s.nodes[k].t, sigma[k]));
      continue;
    }
    t.epochs.push_back(smoothers::OutputCalibrated(earth, x[k].Get(), s.nodes[k].t, sigma[k],
                                                   cal_marginals.cross[k], cal_marginals.P, cal));
  }
  const auto t_cov = std::chrono::steady_clock::now();
  rep.setup_seconds = Seconds(t_rts, t_setup);
  rep.solve_seconds = Seconds(t_setup, t_solved);
  rep.covariance_seconds = Seconds(t_solved, t_cov);
  if (o.dense_output) {
    const std::vector<ImuCalibration> per_state(m > 0 ? n : 0, ImuCalibrationFrom(s.layout, cal));
    internal::DenseFromStates(*dense, s.mechanization, xs, &t, m > 0 ? &per_state : nullptr);
  }
  if (gate_p > 0.0)
    t.log.push_back("t = " + FormatTime(s.nodes.back().t) + " s: batch's gate refused " +
                    std::to_string(refused) + " of " + std::to_string(measurements) +
                    " measurements (" + std::to_string(refused_start) +
                    " against the rts start; after its solve " + std::to_string(refused_after) +
                    " more refused, " + std::to_string(readmitted) + " taken back)");
  t.log.push_back("t = " + FormatTime(s.nodes.back().t) + " s: batch over " + std::to_string(n) +
                  " states, " + std::to_string(rep.iterations) + " iterations, cost " +
                  std::to_string(rep.initial_cost) + " -> " + std::to_string(rep.final_cost) +
                  " for " + std::to_string(rep.num_residuals) + " residuals and " +
                  std::to_string(rep.num_tangent_parameters) + " parameters, " +
                  std::to_string(rep.relinearizations) + " IMU factors re-integrated");
  if (report) *report = rep;
  return t;
}

}  // namespace smoothers
}  // namespace seanav
