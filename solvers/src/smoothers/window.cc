// `window`: the fixed-lag smoother with marginalization (docs/smoothers.md).
//
// One persistent ceres::Problem with fast removal; the window owns its cost functions. Per epoch:
//  1. the motion's factor from the newest state and its prediction of the new state, added
//     (for a voyage the IMU's: preintegration, PredictState, ImuFactor);
//  2. the prediction's covariance from the window's information (the newest state's filtering
//     information, then the new factor): each new measurement's innovation, NIS and chi-square
//     check against it; accepted ones become factors (with the robust loss, if any);
//  3. a few Levenberg-Marquardt iterations warm started from the current values;
//  4. IMU factors whose first state's bias moved past the thresholds are re-integrated there;
//  5. the information at the solution: the newest state's covariance (the online estimate);
//  6. while the window spans more than `window` seconds: the oldest state's marginal covariance
//     (its lagged estimate), then its Schur complement onto the next state as a
//     MarginalizationFactor (Jacobian fixed at this linearization point), and its removal.
//
// With calibration blocks (Setup::layout's after the 15; random constants, as batch's): one
// parameter block c for the whole run, read by every IMU and measurement factor, with its
// zero-mean prior of the setup's sigmas until the first marginalization folds that prior in;
// from then on each marginalization leaves its prior on [x_1; c]. The gate, the online and the
// lagged covariances are then those of [x; c] (AugmentedFilteringInformation,
// AugmentedLagInformation), and every output epoch carries c's estimate at that time.
#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../chi_square.h"
#include "../dense_output.h"
#include "chain.h"
#include "marginalization.h"
#include "seanav/factors/calibrated_measurement_factor.h"
#include "seanav/factors/first_estimate_cost.h"
#include "seanav/factors/marginalization_factor.h"
#include "seanav/factors/measurement_factor.h"
#include "seanav/factors/prior_factor.h"
#include "seanav/factors/so3_manifold.h"

namespace seanav {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Factor {
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;
  ceres::ResidualBlockId id = nullptr;
  /// A re-acquisition's inflated motion factor (Motion::Inflated of `cost`; null: none).
  std::unique_ptr<ceres::CostFunction> inflated;
  /// First-estimate Jacobians: `base()` with the Jacobians of its first state's blocks held at
  /// that state's linearization point (null: plain).
  std::unique_ptr<ceres::CostFunction> first_estimate;
  /// Reads the calibration block after its state's (or states') blocks.
  bool reads_c = false;
  ceres::CostFunction* base() const { return inflated ? inflated.get() : cost.get(); }
  const ceres::CostFunction& active() const { return first_estimate ? *first_estimate : *base(); }
};

// One state in the window, its unary factors (prior or marginalization factor, measurements)
// and the motion factor (the IMU's) to the next state.
struct Slot {
  std::size_t node = 0;
  smoothers::StateBlocks x;
  std::vector<std::unique_ptr<Factor>> unary;
  std::unique_ptr<Factor> motion;  ///< to the next state (null for the newest)
};

class Window {
 public:
  Window(const Dataset* d, const smoothers::Setup& s, const SmootherOptions& o)
      : s_(s),
        o_(o),
        d_(d),
        m_(s.motion->calibration_size()),
        problem_(std::make_unique<ceres::Problem>(smoothers::ProblemOptions(true))),
        so_(smoothers::SolverOptions(o, LinearSolver(o.window_linear_solver), o.window_iterations)),
        cautious_(so_) {
    cautious_.initial_trust_region_radius = 1e4;  // Ceres' default
    cautious_.max_num_iterations = std::max(o.window_iterations, kCautiousIterations);
  }

  /// The epoch being processed (for error messages).
  TimeNs current_t() const { return current_t_; }

  Trajectory Run(WindowReport* report) {
    const EarthModel& earth = *s_.earth;
    if (!s_.nodes.front().measurements.empty())
      throw std::logic_error("window: the first state holds measurements (the setup's rule)");
    if (o_.dense_output && !d_) throw std::logic_error("window: dense output without its data set");
    if (m_ != s_.layout.dim() - kErrorStateDim || s_.calibration_sigma.size() != m_)
      throw std::logic_error("window: the setup's calibration does not match its motion");
    Trajectory t;
    t.estimator = "window";
    if (m_ > 0) t.layout = s_.layout;
    for (const auto& m : s_.models) t.innovation_kinds.push_back({m->kind(), m->components()});
    WindowReport rep;
    // Outputs sized once: growing a vector of 86400 epochs (1.9 kB each) by copying stalled one
    // epoch of the 24 h voyage for half a second.
    t.epochs.reserve(s_.nodes.size());
    t.online.reserve(s_.nodes.size());
    t.innovations.reserve(s_.meas.size());
    for (auto* v : {&rep.epoch_seconds, &rep.solve_seconds, &rep.marginalization_seconds,
                    &rep.covariance_seconds, &rep.preintegration_seconds})
      v->reserve(s_.nodes.size());
    // The first state with its prior.
    AddSlot(0, ToImuState(earth, s_.x0));
    {
      auto f = std::make_unique<Factor>();
      f->cost.reset(factors::PriorFactor::Create(ToImuState(earth, s_.x0),
                                                 FilterCovarianceToTangent(earth, s_.x0, s_.P0)));
      AddUnary(0, std::move(f));
    }
    newest_info_ = InverseOf(s_.P0, earth, s_.x0);
    if (m_ > 0) {
      // The calibration from zero, its prior A c with A = diag(1 / sigma).
      cal_ = Eigen::VectorXd::Zero(m_);
      problem_->AddParameterBlock(cal_.data(), m_);
      const Eigen::MatrixXd A = s_.calibration_sigma.cwiseInverse().asDiagonal();
      cal_info_ = A.transpose() * A;
      cal_prior_ = std::make_unique<ceres::NormalPrior>(A, Eigen::VectorXd::Zero(m_));
      cal_prior_id_ = problem_->AddResidualBlock(cal_prior_.get(), nullptr, cal_.data());
      newest_aug_ = Eigen::MatrixXd::Zero(kErrorStateDim + m_, kErrorStateDim + m_);
      newest_aug_.topLeftCorner<kErrorStateDim, kErrorStateDim>() = newest_info_;
      newest_aug_.bottomRightCorner(m_, m_) = cal_info_;
      Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(kErrorStateDim + m_, kErrorStateDim + m_);
      P0.topLeftCorner<kErrorStateDim, kErrorStateDim>() = s_.P0;
      P0.bottomRightCorner(m_, m_) = s_.calibration_sigma.cwiseAbs2().asDiagonal();
      t.online.push_back(ToEstimate(earth, s_.x0, P0, cal_));
    } else {
      t.online.push_back(ToEstimate(earth, s_.x0, s_.P0));
    }
    std::vector<NominalState> lagged;
    std::vector<ImuCalibration> lagged_cal;  // with calibration blocks: c at each lagged state
    const TimeNs lag = SecondsToNs(o_.window);
    for (std::size_t k = 1; k < s_.nodes.size(); ++k) {
      current_t_ = s_.nodes[k].t;
      const auto t0 = Clock::now();
      Slot& prev = win_.back();
      ImuState x_pred;
      auto f_motion = std::make_unique<Factor>();
      f_motion->cost = m_ > 0 ? s_.motion->CalibratedFactor(k - 1, prev.x.Get(), cal_, &x_pred)
                              : s_.motion->Factor(k - 1, prev.x.Get(), &x_pred);
      f_motion->reads_c = m_ > 0;
      const auto t1 = Clock::now();
      AddSlot(k, x_pred);
      f_motion->id = problem_->AddResidualBlock(f_motion->cost.get(), nullptr,
                                                Blocks(win_.size() - 2, true, m_ > 0));
      prev_of_newest()->motion = std::move(f_motion);
      // The prediction's covariance: the newest state's filtering information, then the new
      // motion factor (J+ = e - c^T (J + a)^-1 c).
      const smoothers::Linearized li = LinearizeMotion(win_.size() - 2);
      Matrix15d P_pred;
      Eigen::MatrixXd P_aug;  // with calibration blocks: over [x; c]
      if (m_ > 0)
        PredictionCovariance(li, &P_aug);
      else
        PredictionCovariance(li, &P_pred);
      const smoothers::Node& node = s_.nodes[k];
      const MeasurementContext ctx = smoothers::NodeContext(s_, k, x_pred);
      for (std::size_t i : node.measurements) {
        const ScheduledMeasurement& sm = s_.meas[i];
        Eigen::MatrixXd H;
        Innovation in;
        in.t = sm.m.t;
        in.kind = sm.model->kind();
        Measurement m = sm.m;
        // The noise the context's rates add (a lever-arm velocity's gyro noise), in the factor
        // and the gate alike.
        const Eigen::MatrixXd R_in = InputNoiseCovariance(*sm.model, x_pred, ctx, sm.m.z);
        const Eigen::MatrixXd R_gate = sm.m.R + R_in;
        m.R = smoothers::FactorCovariance(sm) + R_in;
        auto f = std::make_unique<Factor>();
        if (m_ > 0) {
          // As batch's factor: the rates corrected at the biases and c, the lever arm and time
          // offset applied. The gate's H over [x; c] from the factor's own Jacobian: its
          // residual is -W y, so H = -W^-1 [J_x J_c].
          auto* cf = factors::CalibratedMeasurementFactor::Create(
              sm.model, m, ctx, s_.layout, node.w_ib_b_before, node.f_b_before, !sm.aiding,
              &node.w_ib_b_mean, &node.f_b_mean);
          f->cost.reset(cf);
          f->reads_c = true;
          in.y = cf->Innovation(x_pred, cal_, nullptr);
          const std::vector<double*> p = Blocks(win_.size() - 1, false, true);
          const smoothers::Linearized lm = smoothers::Linearize(*cf, nullptr, p.data());
          Eigen::MatrixXd J(lm.J.rows(), kErrorStateDim + m_);
          J << lm.J, lm.Jc;
          H = -cf->measurement().sqrt_information().lu().solve(J);
          in.S = H * P_aug * H.transpose() + R_gate;
        } else {
          in.y = sm.model->Innovation(x_pred, ctx, sm.m.z, &H);
          in.S = H * P_pred * H.transpose() + R_gate;
        }
        in.nis = in.y.dot(in.S.ldlt().solve(in.y));
        in.rejected = o_.gate_probability > 0.0 && in.nis > Gate(static_cast<int>(in.y.size()));
        // Re-acquisition: after reacquire_after refused measurements of a kind in a row, the
        // next is taken without the check (the window re-solves its states with it, so a run of
        // consistent fixes pulls a drifted window back, which a filter cannot do). When, is the
        // filter's rule (CommonOptions): a run inside a continuing stream (its first refusal
        // within reacquire_gap of the kind's last accepted measurement) is model mismatch and
        // must last reacquire_lockout first; aiding rows (the platform's motion) are never
        // re-acquired.
        int& run = rejected_run_[in.kind];
        if (in.rejected && run == 0) run_start_[in.kind] = in.t;
        const auto la = last_accepted_.find(in.kind);
        const bool after_outage = la == last_accepted_.end() ||
                                  run_start_[in.kind] - la->second >= SecondsToNs(o_.reacquire_gap);
        const bool eligible = !sm.aiding && (after_outage || in.t - run_start_[in.kind] >=
                                                                 SecondsToNs(o_.reacquire_lockout));
        if (in.rejected && o_.reacquire_after > 0 && run >= o_.reacquire_after && eligible) {
          in.rejected = false;
          const double nis_before = in.nis;
          const double scale =
              m_ > 0 ? Reacquire(R_gate, H, &in, &P_aug) : Reacquire(R_gate, H, &in, &P_pred);
          t.log.push_back("t = " + FormatTime(in.t) + " s: window took a " + in.kind +
                          " measurement (NIS " + std::to_string(nis_before) + ") after " +
                          std::to_string(run) + " refused in a row" +
                          (scale > 1.0 ? ", the motion into it inflated by " + std::to_string(scale)
                                       : std::string(", without inflating the motion")));
        }
        run = in.rejected ? run + 1 : 0;
        if (!in.rejected) last_accepted_[in.kind] = in.t;
        rep.rejected += in.rejected;
        t.innovations.push_back(in);
        if (in.rejected) continue;
        if (m_ == 0) f->cost.reset(factors::MeasurementFactor::Create(sm.model, m, ctx));
        f->loss = smoothers::MakeLoss(o_);
        AddUnary(win_.size() - 1, std::move(f));
      }
      // Solve, warm started; an unusable solve is undone (the prediction kept) and reported.
      std::vector<smoothers::StateBlocks> saved;
      for (const Slot& sl : win_) saved.push_back(sl.x);
      const Eigen::VectorXd saved_cal = cal_;
      ceres::Solver::Summary summary;
      ceres::Solve(so_, problem_.get(), &summary);
      if (summary.termination_type == ceres::NO_CONVERGENCE &&
          !(summary.final_cost < summary.initial_cost)) {
        // The Gauss-Newton step raised the cost and was refused: the linearization is poor (a
        // heading tens of degrees off). Without this the window would not move at all, epoch
        // after epoch. Retried with Ceres' cautious trust region and more iterations.
        ceres::Solve(cautious_, problem_.get(), &summary);
        if (rep.cautious_solves++ == 0) first_cautious_ = node.t;
        last_cautious_ = node.t;
      }
      rep.final_cost = summary.final_cost;
      if (!summary.IsSolutionUsable()) {
        for (std::size_t j = 0; j < win_.size(); ++j) win_[j].x = saved[j];
        if (m_ > 0) cal_ = saved_cal;  // in place: the problem holds its data pointer
        ++rep.unusable_solves;
        t.log.push_back("t = " + FormatTime(node.t) + " s: window solve unusable (" +
                        summary.message + "); kept the prediction");
      }
      relinearized_last_ = false;
      for (Slot& sl : win_) {
        if (sl.motion &&
            (m_ > 0 ? s_.motion->RelinearizeCalibrated(sl.motion->cost.get(), sl.x.Get(), cal_)
                    : s_.motion->Relinearize(sl.motion->cost.get(), sl.x.Get()))) {
          ++rep.relinearizations;
          relinearized_last_ = true;
        }
      }
      const auto t2 = Clock::now();
      // The information at the solution: the online estimate.
      smoothers::ChainInformation info = Information();
      std::vector<Matrix15d> filtering;
      std::vector<Eigen::MatrixXd> filtering_aug;
      if (m_ > 0) {
        filtering_aug = smoothers::AugmentedFilteringInformation(info);
        newest_aug_ = filtering_aug.back();
        if (!node.key)
          t.online.push_back(smoothers::OutputCalibrated(
              earth, win_.back().x.Get(), node.t,
              smoothers::InverseSpdX(newest_aug_, "window online"), cal_));
      } else {
        filtering = smoothers::FilteringInformation(info);
        newest_info_ = filtering.back();
        if (!node.key)
          t.online.push_back(
              smoothers::Output(earth, win_.back().x.Get(), node.t,
                                smoothers::InverseSpd(newest_info_, "window online")));
      }
      const auto t3 = Clock::now();
      double marg_s = 0.0;
      while (win_.size() > 1 && node.t - s_.nodes[win_.front().node].t > lag) {
        const auto m0 = Clock::now();
        const Slot& front = win_.front();
        if (!s_.nodes[front.node].key) {
          if (m_ > 0) {
            const Eigen::MatrixXd P = smoothers::InverseSpdX(
                smoothers::AugmentedLagInformation(info, filtering_aug, 0, info.size() - 1),
                "window lagged");
            t.epochs.push_back(
                smoothers::OutputCalibrated(earth, front.x.Get(), s_.nodes[front.node].t, P, cal_));
          } else {
            const Matrix15d P = smoothers::InverseSpd(
                smoothers::LagInformation(info, filtering, 0, info.size() - 1), "window lagged");
            t.epochs.push_back(smoothers::Output(earth, front.x.Get(), s_.nodes[front.node].t, P));
          }
        }
        lagged.push_back(ToNominalState(earth, front.x.Get(), s_.nodes[front.node].t));
        if (m_ > 0) lagged_cal.push_back(ImuCalibrationFrom(s_.layout, cal_));
        MarginalizeFront();
        if (win_.size() > 1 && node.t - s_.nodes[win_.front().node].t > lag) {
          // Another state leaves (after a gap): its lag information needs the new window's.
          info = Information();
          if (m_ > 0)
            filtering_aug = smoothers::AugmentedFilteringInformation(info);
          else
            filtering = smoothers::FilteringInformation(info);
        }
        marg_s += Seconds(m0, Clock::now());
      }
      const auto t4 = Clock::now();
      rep.preintegration_seconds.push_back(Seconds(t0, t1));
      rep.solve_seconds.push_back(Seconds(t1, t2));
      rep.covariance_seconds.push_back(Seconds(t2, t3) + Seconds(t3, t4) - marg_s);
      rep.marginalization_seconds.push_back(marg_s);
      rep.epoch_seconds.push_back(Seconds(t0, t4));
      rep.max_states = std::max(rep.max_states, static_cast<int>(win_.size()));
      rep.max_residual_blocks = std::max(rep.max_residual_blocks, problem_->NumResidualBlocks());
    }
    // The states still in the window at the end: solved once more if IMU factors were
    // re-integrated after the last solve, then their smoothed marginals.
    if (relinearized_last_) {
      ceres::Solver::Summary summary;
      ceres::Solve(so_, problem_.get(), &summary);
      rep.final_cost = summary.final_cost;
    }
    smoothers::CalibrationMarginals cal_marginals;
    const std::vector<Matrix15d> sigma =
        smoothers::Marginals(Information(), m_ > 0 ? &cal_marginals : nullptr);
    for (std::size_t j = 0; j < win_.size(); ++j) {
      const TimeNs tj = s_.nodes[win_[j].node].t;
      if (!s_.nodes[win_[j].node].key) {
        if (m_ > 0) {
          t.epochs.push_back(smoothers::OutputCalibrated(
              earth, win_[j].x.Get(), tj, sigma[j], cal_marginals.cross[j], cal_marginals.P, cal_));
        } else {
          t.epochs.push_back(smoothers::Output(earth, win_[j].x.Get(), tj, sigma[j]));
        }
      }
      lagged.push_back(ToNominalState(earth, win_[j].x.Get(), tj));
      if (m_ > 0) lagged_cal.push_back(ImuCalibrationFrom(s_.layout, cal_));
    }
    if (rep.cautious_solves > 0)
      t.log.push_back("t = " + FormatTime(s_.nodes.back().t) +
                      " s: " + std::to_string(rep.cautious_solves) +
                      " window solves had their Gauss-Newton step refused (the cost rose) and were "
                      "retried with a cautious trust region, between t = " +
                      FormatTime(first_cautious_) + " s and " + FormatTime(last_cautious_) + " s");
    if (smoothers::FlooredInversions() > 0)
      t.log.push_back("t = " + FormatTime(s_.nodes.back().t) +
                      " s: " + std::to_string(smoothers::FlooredInversions()) +
                      " covariances of the window had directions without information "
                      "(eigenvalues floored at 1e-12)");
    if (o_.dense_output)
      internal::DenseFromStates(*d_, s_.mechanization, lagged, &t, m_ > 0 ? &lagged_cal : nullptr);
    if (report) *report = rep;
    return t;
  }

 private:
  static ceres::LinearSolverType LinearSolver(SmootherOptions::LinearSolver s) {
    switch (s) {
      case SmootherOptions::LinearSolver::kDenseNormalCholesky:
        return ceres::DENSE_NORMAL_CHOLESKY;
      case SmootherOptions::LinearSolver::kDenseQr:
        return ceres::DENSE_QR;
      case SmootherOptions::LinearSolver::kSparseNormalCholesky:
        break;
    }
    return ceres::SPARSE_NORMAL_CHOLESKY;
  }

  Slot* prev_of_newest() { return &win_[win_.size() - 2]; }

  static Matrix15d InverseOf(const ErrorCovariance& P0, const EarthModel& earth,
                             const NominalState& x0) {
    return smoothers::InverseSpd(FilterCovarianceToTangent(earth, x0, P0), "window prior");
  }

  double Gate(int dof) {
    if (static_cast<int>(gates_.size()) <= dof) gates_.resize(static_cast<std::size_t>(dof) + 1);
    double& g = gates_[static_cast<std::size_t>(dof)];
    if (g == 0.0) g = internal::ChiSquareQuantile(dof, o_.gate_probability);
    return g;
  }

  void AddSlot(std::size_t node, const ImuState& x) {
    win_.emplace_back();
    Slot& sl = win_.back();
    sl.node = node;
    sl.x.Set(x);
    problem_->AddParameterBlock(sl.x.p, 3);
    problem_->AddParameterBlock(sl.x.q, 4, &quaternion_);
    problem_->AddParameterBlock(sl.x.v, 3);
    problem_->AddParameterBlock(sl.x.bg, 3);
    problem_->AddParameterBlock(sl.x.ba, 3);
  }

  // The parameter blocks of slot j (and j + 1), then the calibration's if c.
  std::vector<double*> Blocks(std::size_t j, bool two, bool c = false) {
    std::vector<double*> p = smoothers::BlockPointers(&win_[j].x, two ? &win_[j + 1].x : nullptr);
    if (c) p.push_back(cal_.data());
    return p;
  }

  void AddUnary(std::size_t j, std::unique_ptr<Factor> f) {
    f->id = problem_->AddResidualBlock(f->cost.get(), f->loss.get(), Blocks(j, false, f->reads_c));
    win_[j].unary.push_back(std::move(f));
  }

  smoothers::Linearized LinearizeMotion(std::size_t j) {
    const std::vector<double*> p = Blocks(j, true, win_[j].motion->reads_c);
    return smoothers::Linearize(win_[j].motion->active(), nullptr, p.data());
  }

  // The newest state's covariance given the window's factors before its measurements: its
  // predecessor's filtering information, then the motion factor li between them
  // (J+ = e - c^T (J + a)^-1 c).
  void PredictionCovariance(const smoothers::Linearized& li, Matrix15d* P) const {
    const auto Ji = li.J.leftCols<kErrorStateDim>();
    const auto Jj = li.J.rightCols<kErrorStateDim>();
    *P = smoothers::InverseSpd(
        Jj.transpose() * Jj -
            (Ji.transpose() * Jj).transpose() *
                smoothers::InverseSpd(newest_info_ + Ji.transpose() * Ji, "window prediction") *
                (Ji.transpose() * Jj),
        "window prediction");
  }
  // With calibration blocks: over [x_{k+1}; c], from the filtering information of [x_k; c]
  // (newest_aug_) and the motion factor's columns on x_k, x_{k+1} and c; x_k eliminated.
  void PredictionCovariance(const smoothers::Linearized& li, Eigen::MatrixXd* P) const {
    constexpr int N = kErrorStateDim;
    const auto Ji = li.J.leftCols<N>();
    const auto Jj = li.J.rightCols<N>();
    const Eigen::MatrixXd& Jc = li.Jc;
    const Matrix15d a = newest_aug_.topLeftCorner<N, N>() + Ji.transpose() * Ji;
    Eigen::MatrixXd b(N, N + m_);  // x_k against [x_{k+1}; c]
    b.leftCols<N>() = Ji.transpose() * Jj;
    b.rightCols(m_) = newest_aug_.topRightCorner(N, m_) + Ji.transpose() * Jc;
    Eigen::MatrixXd q(N + m_, N + m_);  // [x_{k+1}; c]
    q.topLeftCorner<N, N>() = Jj.transpose() * Jj;
    q.topRightCorner(N, m_) = Jj.transpose() * Jc;
    q.bottomLeftCorner(m_, N) = q.topRightCorner(N, m_).transpose();
    q.bottomRightCorner(m_, m_) = newest_aug_.bottomRightCorner(m_, m_) + Jc.transpose() * Jc;
    q.noalias() -= b.transpose() * (smoothers::InverseSpd(a, "window prediction") * b);
    *P = smoothers::InverseSpdX(0.5 * (q + q.transpose()), "window prediction");
  }

  // Re-acquisition of the refused measurement `in` (Jacobian H): the motion factor into the
  // newest state is inflated (Motion::Inflated) by the scale s at which the measurement is
  // typical against the prediction, NIS = dof (the filter's rule, bisection on log s up to
  // 1e12); the factor is replaced and *P_pred, in's S and NIS are those made with it. Returns s,
  // or 1 where the motion cannot be inflated or no s up to 1e12 explains the measurement (then
  // it is taken as it is). R: the measurement's covariance as the gate sees it.
  // P: Matrix15d, or with calibration blocks Eigen::MatrixXd over [x; c].
  template <class Covariance>
  double Reacquire(const Eigen::MatrixXd& R, const Eigen::MatrixXd& H, Innovation* in,
                   Covariance* P_pred) {
    Factor& f = *prev_of_newest()->motion;
    const std::vector<double*> p = Blocks(win_.size() - 2, true, f.reads_c);
    const auto P_of = [&](const ceres::CostFunction& c) {
      Covariance P;
      PredictionCovariance(smoothers::Linearize(c, nullptr, p.data()), &P);
      return P;
    };
    const auto nis_at = [&](const Covariance& P) {
      const Eigen::MatrixXd S = H * P * H.transpose() + R;
      return in->y.dot(S.ldlt().solve(in->y));
    };
    const double dof = static_cast<double>(in->y.size());
    constexpr double kMaxScale = 1e12;
    in->reacquire_scale = 1.0;
    if (f.first_estimate) return 1.0;
    const std::unique_ptr<ceres::CostFunction> widest =
        s_.motion->Inflated(f.cost.get(), kMaxScale);
    if (!widest || !(nis_at(P_of(*widest)) <= dof)) return 1.0;
    double lo = 0.0, hi = std::log(kMaxScale);
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (nis_at(P_of(*s_.motion->Inflated(f.cost.get(), std::exp(mid)))) > dof ? lo : hi) = mid;
    }
    const double scale = std::exp(hi);
    f.inflated = s_.motion->Inflated(f.cost.get(), scale);
    *P_pred = P_of(*f.inflated);
    problem_->RemoveResidualBlock(f.id);
    f.id = problem_->AddResidualBlock(f.base(), nullptr, Blocks(win_.size() - 2, true, f.reads_c));
    in->reacquire_scale = scale;
    in->S = H * *P_pred * H.transpose() + R;
    in->nis = in->y.dot(in->S.ldlt().solve(in->y));
    return scale;
  }

  // With calibration blocks ordered (the augmented recursions need who gave what).
  smoothers::ChainInformation Information() {
    smoothers::ChainInformation info(win_.size(), m_, m_ > 0);
    for (std::size_t j = 0; j < win_.size(); ++j) {
      for (const auto& f : win_[j].unary) {
        const std::vector<double*> p = Blocks(j, false, f->reads_c);
        info.Add(j, smoothers::Linearize(f->active(), f->loss.get(), p.data()));
      }
      if (win_[j].motion) info.Add(j, LinearizeMotion(j));
    }
    if (cal_prior_id_) info.AddCalibration(cal_info_);
    return info;
  }

  // The oldest state out by a Schur complement: the linearized cost of its factors over (x_0,
  // x_1), minimized over x_0, is 1/2 |r0 + J (x_1 (-) x_1,lin)|^2 + const with J^T J = H11 -
  // H10 H00^-1 H01 and J^T r0 = g1 - H10 H00^-1 g0.
  void MarginalizeFront() {
    if (m_ > 0) return MarginalizeFrontCalibrated();
    constexpr int N = kErrorStateDim;
    Slot& front = win_.front();
    smoothers::PairInformation H = smoothers::PairInformation::Zero();
    smoothers::PairGradient g = smoothers::PairGradient::Zero();
    {
      const std::vector<double*> p = Blocks(0, false);
      for (const auto& f : front.unary) {
        const smoothers::Linearized l = smoothers::Linearize(f->active(), f->loss.get(), p.data());
        H.topLeftCorner<N, N>() += l.J.transpose() * l.J;
        g.head<N>() += l.g;
      }
      const smoothers::Linearized l = LinearizeMotion(0);
      H += l.J.transpose() * l.J;
      g += l.g;
    }
    ReplaceFrontByPrior(smoothers::MarginalizeFirst(H, g));
  }

  // MarginalizeFront with calibration blocks: the linearized cost of the oldest state's factors
  // over (x_0, x_1, c) (and the calibration's own prior, the first time), minimized over x_0,
  // left as a MarginalizationFactor on [x_1; c].
  void MarginalizeFrontCalibrated() {
    constexpr int N = kErrorStateDim;
    const int n = 2 * N + m_;
    Slot& front = win_.front();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    // A factor's linearization into the joint over (x_0, x_1, c).
    const auto add = [&](const smoothers::Linearized& l) {
      const int w = static_cast<int>(l.J.cols());  // 15 or 30
      H.topLeftCorner(w, w) += l.J.transpose() * l.J;
      g.head(w) += l.g;
      if (l.Jc.cols() == 0) return;
      const Eigen::MatrixXd xc = l.J.transpose() * l.Jc;
      H.block(0, 2 * N, w, m_) += xc;
      H.block(2 * N, 0, m_, w) += xc.transpose();
      H.bottomRightCorner(m_, m_) += l.Jc.transpose() * l.Jc;
      g.tail(m_) += l.gc;
    };
    for (const auto& f : front.unary) {
      const std::vector<double*> p = Blocks(0, false, f->reads_c);
      add(smoothers::Linearize(f->active(), f->loss.get(), p.data()));
    }
    add(LinearizeMotion(0));
    if (cal_prior_id_) {
      // The calibration's prior, folded into the marginalization factor from now on.
      H.bottomRightCorner(m_, m_) += cal_info_;
      g.tail(m_) += cal_info_ * cal_;
      problem_->RemoveResidualBlock(cal_prior_id_);
      cal_prior_id_ = nullptr;
    }
    ReplaceFrontByPrior(smoothers::MarginalizeFirst(H, g, N));
  }

  // Removes the oldest state's factors and blocks and leaves `prior` on the new oldest state (and
  // on c, with calibration blocks), linearized at their current values. Its rows go in factors of
  // at most kMaxResiduals (the smoothers' fixed-capacity linearization; the same sum of squares):
  // one without calibration.
  void ReplaceFrontByPrior(const smoothers::MarginalPrior& prior) {
    Slot& front = win_.front();
    for (auto& f : front.unary) problem_->RemoveResidualBlock(f->id);
    problem_->RemoveResidualBlock(front.motion->id);
    for (int b = 0; b < 5; ++b) problem_->RemoveParameterBlock(front.x.block(b));
    win_.pop_front();
    Slot& next = win_.front();
    std::vector<factors::MarginalizationFactor::Block> blocks(m_ > 0 ? 6 : 5);
    const int sizes[5] = {3, 4, 3, 3, 3};
    for (int b = 0; b < 5; ++b) {
      blocks[static_cast<std::size_t>(b)].x_lin.assign(next.x.block(b), next.x.block(b) + sizes[b]);
      blocks[static_cast<std::size_t>(b)].manifold = b == 1 ? &quaternion_ : nullptr;
    }
    if (m_ > 0) blocks[5].x_lin.assign(cal_.data(), cal_.data() + m_);
    const int rows = static_cast<int>(prior.r0.size());
    std::size_t added = 0;
    int r = 0;
    do {  // at least one factor: an empty prior is refused by Create
      const int nr = std::min(smoothers::kMaxResiduals, rows - r);
      auto f = std::make_unique<Factor>();
      f->cost.reset(factors::MarginalizationFactor::Create(blocks, prior.r0.segment(r, nr),
                                                           prior.J.middleRows(r, nr)));
      f->reads_c = m_ > 0;
      AddUnary(0, std::move(f));
      ++added;
    } while ((r += smoothers::kMaxResiduals) < rows);
    HoldFirstEstimates(added);
  }

  // With first-estimate Jacobians: the new oldest state's factors other than its new
  // marginalization factors (the last `prior_factors` unaries) hold the Jacobians of its blocks at
  // their current values from now on (the calibration's are not held).
  void HoldFirstEstimates(std::size_t prior_factors) {
    const int sizes[5] = {3, 4, 3, 3, 3};
    if (o_.first_estimate_jacobians) {
      // The new oldest state's other factors: Jacobians of its blocks held at x_lin from now on
      // (its factors made after it became the oldest: none; it has all its measurements).
      Slot& front_now = win_.front();
      std::vector<Factor*> others;
      for (std::size_t u = 0; u + prior_factors < front_now.unary.size(); ++u)
        others.push_back(front_now.unary[u].get());
      if (front_now.motion) others.push_back(front_now.motion.get());
      for (Factor* h : others) {
        if (h->first_estimate) continue;
        const bool two = h == front_now.motion.get();
        problem_->RemoveResidualBlock(h->id);
        std::vector<factors::FirstEstimateCost::Block> held(5);  // the calibration's not held
        for (int b = 0; b < 5; ++b) {
          held[static_cast<std::size_t>(b)].x_lin.assign(front_now.x.block(b),
                                                         front_now.x.block(b) + sizes[b]);
          held[static_cast<std::size_t>(b)].manifold = b == 1 ? &quaternion_ : nullptr;
        }
        h->first_estimate =
            std::make_unique<factors::FirstEstimateCost>(h->base(), std::move(held));
        h->id = problem_->AddResidualBlock(h->first_estimate.get(), h->loss.get(),
                                           Blocks(0, two, h->reads_c));
      }
    }
  }

  const smoothers::Setup& s_;
  const SmootherOptions& o_;
  const Dataset* d_;  ///< for the dense output
  factors::RightQuaternionManifold quaternion_;
  std::deque<Slot> win_;  // before the problem: destroyed after it
  // Calibration blocks (Setup::layout's after the 15; 0: none), before the problem as win_.
  int m_ = 0;
  Eigen::VectorXd cal_;       ///< the estimate: one parameter block (never resized)
  Eigen::MatrixXd cal_info_;  ///< its prior's information, diag(1 / sigma^2)
  std::unique_ptr<ceres::CostFunction> cal_prior_;
  ceres::ResidualBlockId cal_prior_id_ = nullptr;  ///< until the first marginalization
  Eigen::MatrixXd newest_aug_;                     ///< the newest [x; c]'s filtering information
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Solver::Options so_;
  ceres::Solver::Options cautious_;  ///< after a refused Gauss-Newton step
  static constexpr int kCautiousIterations = 10;
  TimeNs first_cautious_ = 0, last_cautious_ = 0;
  Matrix15d newest_info_ = Matrix15d::Identity();
  std::vector<double> gates_;
  bool relinearized_last_ = false;           ///< IMU factors re-integrated after the last solve
  std::map<std::string, int> rejected_run_;  ///< refused measurements in a row, per kind
  /// Per kind: the last accepted measurement's time, and the current run's first refusal.
  std::map<std::string, TimeNs> last_accepted_, run_start_;
  TimeNs current_t_ = 0;
};

}  // namespace

namespace smoothers {

Trajectory WindowOn(const Setup& s, const SmootherOptions& o, const Dataset* dense,
                    WindowReport* report) {
  FlooredInversions() = 0;
  Window w(dense, s, o);
  try {
    return w.Run(report);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("window, at the epoch t = " + FormatTime(w.current_t()) +
                             " s: " + e.what());
  }
}

}  // namespace smoothers

Trajectory RunWindow(const Dataset& d, const SmootherOptions& o, WindowReport* report) {
  const smoothers::Setup s = smoothers::MakeSetup(d, o);
  return smoothers::WindowOn(s, o, &d, report);
}

}  // namespace seanav
