// ScheduleMeasurements: what a data set gives every estimator (solvers/schedule.h).
#include "seanav/solvers/schedule.h"

#include <algorithm>
#include <stdexcept>

#include "seanav/core/gnss_measurement.h"
#include "seanav/solvers/aiding.h"

namespace seanav {

std::vector<ScheduledMeasurement> ScheduleMeasurements(
    const Dataset& d, const CommonOptions& options, const EarthModel& earth,
    std::vector<std::unique_ptr<MeasurementModel>>* models) {
  const Eigen::Vector3d lever =
      options.use_lever_arm ? d.info.gnss.lever_arm_b : Eigen::Vector3d::Zero();
  for (const std::string& k : options.use)
    if (!FindMeasurementKind(k)) {
      std::string known;
      for (const MeasurementKindInfo* i : MeasurementKinds())
        known += (known.empty() ? "" : ", ") + i->kind;
      throw std::invalid_argument("option 'use': '" + k +
                                  "' is not a registered measurement kind (registered: " + known +
                                  ")");
    }
  const auto used = [&](const std::string& kind) {
    return options.use.empty() ||
           std::find(options.use.begin(), options.use.end(), kind) != options.use.end();
  };
  const bool use_position = options.use_position && used("gnss_position");
  const bool use_velocity = options.use_velocity && used("gnss_velocity");
  models->clear();
  models->push_back(std::make_unique<GnssPositionModel>(lever));
  models->push_back(std::make_unique<GnssVelocityModel>(lever));
  const MeasurementModel* pos = (*models)[0].get();
  const MeasurementModel* vel = (*models)[1].get();
  std::vector<ScheduledMeasurement> out;
  const TimeNs gnss_latency = SecondsToNs(d.info.gnss.latency);
  const TimeNs velocity_latency = SecondsToNs(d.info.gnss.VelocityLatency());
  // A correlated error (gnss.correlated: Gauss-Markov, sigma s, time tau) sampled every dt
  // carries the information of a white error of variance s^2 2 tau / dt: the same spectral
  // density at low frequency (Maybeck 1979, Sec. 4.11; Brown & Hwang 2012, Sec. 2.9), which is
  // what a filter averaging over more than tau sees. The gain uses that, the gate the fix's own
  // covariance.
  const GnssSetup& gs = d.info.gnss;
  auto gain_covariance = [&](const Eigen::Matrix3d& R, const Eigen::Vector3d& sigma_c,
                             double tau) -> Eigen::MatrixXd {
    if (!options.unmodelled_noise || sigma_c.isZero()) return {};
    const double k = std::max(1.0, 2.0 * tau * gs.rate_hz);
    return R + Eigen::Matrix3d(sigma_c.cwiseAbs2().asDiagonal()) * (k - 1.0);
  };
  for (const GnssFix& fix : d.gnss) {
    const TimeNs t = fix.t - gnss_latency;        // time of validity
    const TimeNs t_v = fix.t - velocity_latency;  // the velocity's (GnssSetup::velocity_latency)
    if (use_position && t > d.info.initial.t) {
      const Eigen::Matrix3d R = fix.PositionCovariance();
      ScheduledMeasurement s{pos,
                             {t, GnssFixInWorld(earth, fix.pos), R},
                             gain_covariance(R, gs.correlated_sigma_pos, gs.correlated_tau_pos)};
      out.push_back(std::move(s));
    }
    if (use_velocity && fix.has_velocity && t_v > d.info.initial.t) {
      const Eigen::Matrix3d R = fix.VelocityCovariance();
      ScheduledMeasurement s{vel,
                             {t_v, fix.v_n, R},
                             gain_covariance(R, gs.correlated_sigma_vel, gs.correlated_tau_vel)};
      out.push_back(std::move(s));
    }
  }
  // Every further series through its registered kind's model, the aiding rows among them.
  std::vector<RestWindow> rest;
  std::vector<MeasurementSeries> series_all = d.series;
  const std::size_t own = series_all.size();  // the data set's; the aiding rows follow
  for (MeasurementSeries& s : AidingSeries(d, options.aiding, &rest))
    series_all.push_back(std::move(s));
  for (std::size_t si = 0; si < series_all.size(); ++si) {
    const MeasurementSeries& series = series_all[si];
    if (!used(series.kind)) continue;  // left out by the option 'use'
    const MeasurementKindInfo* info = FindMeasurementKind(series.kind);
    if (!info)
      throw std::invalid_argument("the data set has " + series.kind +
                                  " measurements but no such kind is registered");
    // The zero angular rate predicts the raw gyro reading as b_g + the Earth rate: it has no
    // place yet for the gyro's calibration terms (the g-sensitivity alone, S_g g, is a bias at
    // rest), so a state that estimates them cannot take it.
    if (series.kind == "zero_angular_rate" && !series.rows.empty())
      for (const std::string& b : options.calibration)
        if (b.rfind("gyro_", 0) == 0)
          throw std::invalid_argument(
              "the zero angular rate updates (" + std::to_string(series.rows.size()) +
              " rest windows) do not model the gyro calibration block '" + b +
              "' yet: set zero_angular_rate=false, or leave the gyro blocks out");
    models->push_back(info->make(series.params));
    const MeasurementModel* model = models->back().get();
    const TimeNs latency = SecondsToNs(series.latency);
    for (const Measurement& row : series.rows) {
      Measurement m = row;
      m.t = row.t - latency;
      if (m.t <= d.info.initial.t) continue;  // before the start: not used
      out.push_back({model, std::move(m), {}, false, si >= own});
    }
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const ScheduledMeasurement& a, const ScheduledMeasurement& b) { return a.m.t < b.m.t; });
  // Mark what lies in a still window (t_start, t_end]; both lists are in time order.
  std::size_t r = 0;
  for (ScheduledMeasurement& m : out) {
    while (r < rest.size() && rest[r].t_end < m.m.t) ++r;
    m.still = r < rest.size() && m.m.t > rest[r].t_start;
  }
  return out;
}

}  // namespace seanav
