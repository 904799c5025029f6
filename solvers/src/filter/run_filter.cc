// RunFilter: the filter over a data set, measurements at their exact times (solvers/eskf.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/gnss_measurement.h"
#include "seanav/solvers/eskf.h"

namespace seanav {

EarthModelOptions ProcessingEarth(const Dataset& d, const FilterOptions& options) {
  EarthModelOptions earth = d.info.earth;
  if (options.force_flat_earth && !earth.flat_earth) {
    earth.flat_earth = true;
    earth.flat_gravity = std::numeric_limits<double>::quiet_NaN();  // normal gravity at the origin
  }
  return earth;
}

Trajectory RunFilter(const Dataset& d, const FilterOptions& options,
                     std::vector<SmootherEpoch>* smoother) {
  FilterOptions opt = options;
  if (opt.noise_from_dataset) opt.noise = d.info.imu_noise;
  opt.noise_from_dataset = false;
  opt.unmodelled = d.info.imu_unmodelled;
  opt.record_for_smoother = smoother != nullptr;
  const EarthModelOptions earth = ProcessingEarth(d, opt);
  NominalState x0;
  ErrorCovariance P0;
  InitialFromDataset(d, earth, &x0, &P0);
  if (const std::string e = opt.Validate(); !e.empty())
    throw std::invalid_argument("filter options: " + e);
  const StateLayout layout = LayoutOf(opt);
  // The estimated calibration terms are states, no longer honest noise nor a bias prior.
  const ImuUnmodelledErrors unmodelled = WithoutEstimated(opt.unmodelled, layout);
  if (opt.unmodelled_noise && !unmodelled.IsZero()) {
    // The unmodelled errors' part that is constant while the vessel is level is a bias: it
    // widens the bias prior.
    const double g = std::abs(EarthModel(earth).Gravity(x0.nav.pos_llh_or_ned)(2));
    UnmodelledBiasPrior(unmodelled, g, &P0);
  }
  const Eigen::VectorXd calibration_sigma = CalibrationPrior(layout, d.info.imu_unmodelled, opt);
  Eigen::MatrixXd P0_full = Eigen::MatrixXd::Zero(layout.dim(), layout.dim());
  P0_full.topLeftCorner<15, 15>() = P0;
  P0_full.bottomRightCorner(calibration_sigma.size(), calibration_sigma.size()) =
      calibration_sigma.cwiseAbs2().asDiagonal();
  ErrorStateFilter f(opt, earth, x0, P0_full, calibration_sigma);

  std::vector<std::unique_ptr<MeasurementModel>> models;
  const std::vector<ScheduledMeasurement> meas = ScheduleMeasurements(d, opt, f.earth(), &models);
  // Output epochs: every fix time after the start (also when updates are off, as for `ins`) and
  // every measurement time.
  std::vector<TimeNs> epochs;
  const TimeNs gnss_latency = SecondsToNs(d.info.gnss.latency);
  for (const GnssFix& fix : d.gnss)
    if (fix.t - gnss_latency > x0.nav.t) epochs.push_back(fix.t - gnss_latency);
  for (const ScheduledMeasurement& m : meas) epochs.push_back(m.m.t);
  std::sort(epochs.begin(), epochs.end());
  epochs.erase(std::unique(epochs.begin(), epochs.end()), epochs.end());
  // For the smoother, key epochs inside the gaps: no step between record epochs longer than
  // key_interval (a last step shorter than a quarter of it merged), as the smoothers' states.
  std::vector<bool> is_key(epochs.size(), false);
  if (smoother) {
    const TimeNs key = SecondsToNs(opt.key_interval);
    const TimeNs t_end = d.imu.empty() ? x0.nav.t : d.imu.back().t;
    std::vector<TimeNs> all;
    std::vector<bool> keyed;
    TimeNs last = x0.nav.t;
    const auto fill_to = [&](TimeNs to) {
      while (to - last > key + key / 4) {
        last += key;
        all.push_back(last);
        keyed.push_back(true);
      }
    };
    for (const TimeNs te : epochs) {
      if (te > t_end) break;
      fill_to(te);
      all.push_back(te);
      keyed.push_back(false);
      last = te;
    }
    fill_to(t_end);
    epochs = std::move(all);
    is_key = std::move(keyed);
  }

  Trajectory out;
  out.layout = layout;
  for (const auto& m : models) out.innovation_kinds.push_back({m->kind(), m->components()});
  out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P(), f.calibration()));
  if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
  if (smoother) {
    smoother->clear();
    SmootherEpoch s;
    s.predicted = s.updated = f.state();
    s.calibration_predicted = s.calibration_updated = f.calibration();
    s.P_predicted = s.P_updated = f.P();
    s.Phi = Eigen::MatrixXd::Identity(layout.dim(), layout.dim());
    smoother->push_back(s);
  }
  std::size_t ei = 0, mi = 0;
  TimeNs t_prev = x0.nav.t;
  // IMU gaps: the row's rates held over the gap in steps of the data set's interval, with the
  // gap's extra noise (core/imu_faults.h).
  const TimeNs nominal = static_cast<TimeNs>(std::llround(1e9 / d.info.imu_rate_hz));
  // `row_dt`: the whole row's interval, the one its rates are averaged over (the smoothers'
  // Node::rate_dt), also for a part of it up to a measurement time.
  const auto propagate = [&](const ImuIncrement& part, double row_dt) {
    for (const ImuIncrement& p : SplitImuGap(part, nominal, opt.imu_gap)) f.Propagate(p, row_dt);
  };
  for (const ImuSample& s : d.imu) {
    const ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
    const bool gap = SplitImuGap(inc, nominal, opt.imu_gap).size() > 1;
    if (gap) {
      const auto q = ImuGapNoise(NsToSeconds(inc.dt), opt.imu_gap);
      f.SetGapNoise(q.first, q.second);
    }
    TimeNs cur = t_prev;
    while (ei < epochs.size() && epochs[ei] <= s.t) {
      const bool key = is_key[ei];
      const TimeNs te = epochs[ei++];
      if (te > cur) {
        propagate(inc.Part(te - cur), NsToSeconds(inc.dt));
        cur = te;
      }
      f.FlushCovariance();
      SmootherEpoch se;
      se.key = key;
      if (smoother) {
        se.predicted = f.state();
        se.calibration_predicted = f.calibration();
        se.P_predicted = f.P();
        se.Phi = f.transition();
      }
      for (; mi < meas.size() && meas[mi].m.t == te; ++mi) {
        if (!opt.updates) continue;
        f.HoldHeading(opt.hold_heading_at_rest && meas[mi].still);
        out.innovations.push_back(f.Update(*meas[mi].model, meas[mi].m,
                                           meas[mi].R_gain.size() ? &meas[mi].R_gain : nullptr,
                                           !meas[mi].aiding, !meas[mi].aiding));
        f.HoldHeading(false);
      }
      if (smoother) {
        // A re-acquisition's scaling P -> D P D is part of this epoch's transition: the smoother
        // sees the prediction scaled as the update did, and Phi -> D Phi, so P- = Phi P+ Phi^T +
        // Q still holds with Q >= 0 (D Q D). Taken as process noise instead (P- scaled, Phi
        // not), P- - Phi P+ Phi^T is indefinite (the bias block unscaled, its cross terms
        // scaled), and the backward pass gave negative variances (docs/estimators.md).
        if (f.covariance_scale() != 1.0) {
          const Eigen::VectorXd& D = f.covariance_scaling();
          se.P_predicted = D.asDiagonal() * se.P_predicted * D.asDiagonal();
          se.Phi = D.asDiagonal() * se.Phi;
        }
        se.updated = f.state();
        se.calibration_updated = f.calibration();
        se.P_updated = f.P();
        smoother->push_back(se);
        f.ResetTransition();
      }
      if (!key) out.epochs.push_back(ToEstimate(f.earth(), f.state(), f.P(), f.calibration()));
    }
    if (s.t > cur) propagate(inc.Part(s.t - cur), NsToSeconds(inc.dt));
    if (gap) f.SetGapNoise(0.0, 0.0);
    if (opt.dense_output) out.dense.push_back(ToEstimate(f.earth(), f.state()));
    t_prev = s.t;
  }
  out.log = f.log();
  return out;
}

}  // namespace seanav
