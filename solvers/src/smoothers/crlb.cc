// `crlb`: the posterior Cramer-Rao bound of the smoothers' problem (docs/smoothers.md).
//
// The Fisher information of the factors at the true states and biases (truth.csv), prior
// included: for a Gaussian factor r(x) (whitened) it is J^T J at the truth, the same
// block-tridiagonal matrix the smoothers factorize at their estimate. From it (Tichavsky,
// Muravchik and Nehorai 1998, "Posterior Cramer-Rao bounds for discrete-time nonlinear
// filtering", IEEE Trans. Signal Processing 46(5)):
//  - S (smoothing): the diagonal blocks of its inverse;
//  - F (filtering): the forward recursion J_{k+1} = D22 - D21 (J_k + D11)^-1 D12;
//  - L (lag): the information of state k given the factors up to the first state more than
//    `window` seconds after it (what `window` has used when state k leaves it).
// With calibration blocks (batch's static ones) the information is bordered by them and the
// three bounds are those of [x_k; c] (AugmentedFilteringInformation, AugmentedLagInformation).
// Their Jacobians are taken at the calibration's prior mean, zero: no data set records the true
// terms where a solver may read them (the simulator's draws are its provenance), and the
// information's dependence on them is of their own relative size (1e-4 to 1e-2).
// The bound holds for the model: on model-matched data. Each seed's true biases differ, so
// Monte Carlo averages it over the seeds.
#include <map>
#include <stdexcept>
#include <vector>

#include "chain.h"
#include "seanav/factors/calibrated_measurement_factor.h"
#include "seanav/factors/measurement_factor.h"
#include "seanav/factors/prior_factor.h"

namespace seanav {

Trajectory RunCrlb(const Dataset& d, const SmootherOptions& o) {
  if (d.truth.empty())
    throw std::invalid_argument(
        "crlb needs the data set's truth (truth.csv): the bound is the information at the true "
        "states, and this data set has none");
  // The IMU factors integrated at the true biases, whatever imu_bias_at_initial says.
  SmootherOptions at_truth = o;
  at_truth.imu_bias_at_initial = false;
  const smoothers::Setup s = smoothers::MakeSetup(d, at_truth);
  std::map<TimeNs, const TruthRecord*> truth;
  for (const TruthRecord& r : d.truth) truth[r.t] = &r;
  std::vector<NominalState> x(s.nodes.size());
  for (std::size_t k = 0; k < s.nodes.size(); ++k) {
    const auto it = truth.find(s.nodes[k].t);
    if (it == truth.end())
      throw std::invalid_argument("crlb: no truth row at t = " + FormatTime(s.nodes[k].t) +
                                  " s, a state time (the truth rate must include every GNSS "
                                  "epoch and key state; key_interval " +
                                  std::to_string(o.key_interval) + " s)");
    const TruthRecord& r = *it->second;
    NominalState& xn = x[k];
    xn.nav.t = r.t;
    xn.nav.pos_llh_or_ned = s.earth->FromGeodetic(r.pos);
    xn.nav.v_n = r.v_n;
    xn.nav.q_nb = r.q_nb;
    xn.b_g = r.b_g;
    xn.b_a = r.b_a;
  }
  return smoothers::CrlbOn(s, at_truth, x);
}

namespace smoothers {

Trajectory CrlbOn(const Setup& s, const SmootherOptions& o,
                  const std::vector<NominalState>& truth) {
  const EarthModel& earth = *s.earth;
  const int nc = s.motion->calibration_size();
  Eigen::VectorXd cal = Eigen::VectorXd::Zero(nc);  // the prior mean (file comment)
  const std::size_t n = s.nodes.size();
  if (truth.size() != n)
    throw std::invalid_argument("crlb: " + std::to_string(truth.size()) + " true states for " +
                                std::to_string(n) + " nodes");
  std::vector<StateBlocks> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k].Set(ToImuState(earth, truth[k]));
  const auto blocks = [&](std::size_t k, bool two) {
    return BlockPointers(&x[k], two ? &x[k + 1] : nullptr);
  };
  const auto with_cal = [&](std::vector<double*> p) {
    p.push_back(cal.data());
    return p;
  };
  ChainInformation info(n, nc, nc > 0);
  if (nc > 0) {
    if (s.calibration_sigma.size() != nc)
      throw std::logic_error("crlb: the setup's calibration does not match its motion");
    info.AddCalibration(s.calibration_sigma.cwiseAbs2().cwiseInverse().asDiagonal());
  }
  {
    // The prior's information, P0^-1 mapped to the tangent, at the true initial state.
    std::unique_ptr<ceres::CostFunction> prior(
        factors::PriorFactor::Create(x[0].Get(), FilterCovarianceToTangent(earth, truth[0], s.P0)));
    const std::vector<double*> p = blocks(0, false);
    info.Add(0, Linearize(*prior, nullptr, p.data()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const ImuState sk = x[k].Get();
    for (std::size_t i : s.nodes[k].measurements) {
      const ScheduledMeasurement& sm = s.meas[i];
      Measurement m = sm.m;
      const MeasurementContext ctx = NodeContext(s, k, sk);
      m.R = FactorCovariance(sm) + InputNoiseCovariance(*sm.model, sk, ctx, sm.m.z);
      std::unique_ptr<ceres::CostFunction> f;
      if (nc > 0) {
        f.reset(factors::CalibratedMeasurementFactor::Create(
            sm.model, m, ctx, s.layout, s.nodes[k].w_ib_b_before, s.nodes[k].f_b_before, !sm.aiding,
            &s.nodes[k].w_ib_b_mean, &s.nodes[k].f_b_mean));
      } else {
        f.reset(factors::MeasurementFactor::Create(sm.model, m, ctx));
      }
      const std::vector<double*> p = nc > 0 ? with_cal(blocks(k, false)) : blocks(k, false);
      info.Add(k, Linearize(*f, nullptr, p.data()));
    }
    if (k + 1 < n) {
      const std::unique_ptr<ceres::CostFunction> f =
          nc > 0 ? s.motion->CalibratedFactor(k, sk, cal, nullptr)
                 : s.motion->Factor(k, sk, nullptr);
      const std::vector<double*> p = nc > 0 ? with_cal(blocks(k, true)) : blocks(k, true);
      info.Add(k, Linearize(*f, nullptr, p.data()));
    }
  }
  CalibrationMarginals cal_smoothing;
  const std::vector<Matrix15d> smoothing = Marginals(info, &cal_smoothing);
  const std::vector<Matrix15d> filtering =
      nc > 0 ? std::vector<Matrix15d>{} : FilteringInformation(info);
  const std::vector<Eigen::MatrixXd> filtering_aug =
      nc > 0 ? AugmentedFilteringInformation(info) : std::vector<Eigen::MatrixXd>{};
  const TimeNs lag = SecondsToNs(o.window);
  Trajectory t;
  t.estimator = "crlb";
  t.layout = s.layout;
  std::size_t last = 0;  // the first state more than `window` after state k (or the last state)
  for (std::size_t k = 0; k < n; ++k) {
    while (last + 1 < n && s.nodes[last].t - s.nodes[k].t <= lag) ++last;
    if (s.nodes[k].key) continue;  // the estimators output measurement epochs only
    const auto sigma = [&](const Matrix15d& P_tangent) -> Vector15d {
      return TangentCovarianceToFilter(earth, truth[k], P_tangent)
          .diagonal()
          .cwiseMax(0.0)
          .cwiseSqrt();
    };
    BoundEpoch b;
    b.t = s.nodes[k].t;
    b.smoothing = sigma(smoothing[k]);
    if (nc == 0) {
      b.filtering = sigma(InverseSpd(filtering[k], "crlb filtering bound"));
      b.lag = sigma(InverseSpd(LagInformation(info, filtering, k, last), "crlb lag bound"));
    } else {
      const auto split = [&](const Eigen::MatrixXd& P, Vector15d* nav, Eigen::VectorXd* c) {
        *nav = sigma(P.topLeftCorner<kErrorStateDim, kErrorStateDim>());
        *c = P.diagonal().tail(nc).cwiseMax(0.0).cwiseSqrt();
      };
      split(InverseSpdX(filtering_aug[k], "crlb filtering bound"), &b.filtering,
            &b.calibration_filtering);
      split(InverseSpdX(AugmentedLagInformation(info, filtering_aug, k, last), "crlb lag bound"),
            &b.lag, &b.calibration_lag);
      b.calibration_smoothing = cal_smoothing.P.diagonal().cwiseMax(0.0).cwiseSqrt();
    }
    t.bounds.push_back(b);
  }
  return t;
}

}  // namespace smoothers
}  // namespace seanav
