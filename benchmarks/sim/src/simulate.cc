#include "seanav/sim/simulate.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "seanav/core/measurement.h"
#include "seanav/core/so3.h"
#include "seanav/sim/provenance.h"
#include "seanav/sim/random.h"

namespace seanav::sim {

std::string SimulationOptions::Validate() const {
  if (model != "matched" && model != "realistic" && model != "calibration")
    return "model must be 'matched', 'realistic' or 'calibration' (got '" + model + "')";
  if (!(truth_rate_hz >= 0.0) || !std::isfinite(truth_rate_hz)) return "truth rate must be >= 0 Hz";
  return {};
}

Truth MakeTruth(const Scenario& sc) {
  const EarthModel earth(sc.earth);
  std::shared_ptr<const WaveMotion> waves;
  if (sc.has_waves && sc.sea.significant_height > 0.0)
    waves = std::make_shared<WaveMotion>(sc.sea, StreamSeed(sc.StreamKey(), sc.wave_seed, "waves"));
  return Truth(sc.MakeVoyage(), sc.earth, earth.FromGeodetic(sc.earth.origin),
               SecondsToNs(sc.start_time), waves, sc.imu_offset_b);
}

namespace {

// What a datasheet tells the estimators of the errors outside their model: the sigmas of `r`,
// not the values drawn for a run (those stay in the simulator's record).
ImuUnmodelledErrors StatedErrors(const RealisticImuParams& r) {
  ImuUnmodelledErrors u;
  u.gyro_scale = r.gyro_scale_sigma;
  u.accel_scale = r.accel_scale_sigma;
  u.gyro_misalignment = r.gyro_misalignment_sigma;
  u.accel_misalignment = r.accel_misalignment_sigma;
  u.accel_vertical_coupling = r.accel_vertical_coupling_sigma;
  u.gyro_g_sensitivity = r.gyro_g_sensitivity_sigma;
  // The bias instability an Allan plot of the sensor shows: the flicker-like terms' and the
  // Gauss-Markov bias's together (a datasheet has no separate line for the latter).
  u.gyro_bias_instability = StatedBiasInstability(r.gyro_bias_instability, r.gyro_bias_gm);
  u.accel_bias_instability = StatedBiasInstability(r.accel_bias_instability, r.accel_bias_gm);
  return u;
}

TimeNs ImuInterval(const Scenario& sc) {
  return static_cast<TimeNs>(std::llround(1e9 / sc.imu_rate_hz));
}

Scenario Checked(const Scenario& sc) {
  if (const std::string e = sc.Validate(); !e.empty())
    throw std::invalid_argument("scenario " + sc.name + ": " + e);
  return sc;
}

}  // namespace

VoyageCache::VoyageCache(const Scenario& scenario)
    : scenario_(Checked(scenario)), truth_(MakeTruth(scenario_)), dt_(ImuInterval(scenario_)) {
  const TimeNs t0 = truth_.t0();
  const long n = static_cast<long>((truth_.t_end() - t0) / dt_);
  imu_.reserve(static_cast<std::size_t>(n));
  for (long k = 1; k <= n; ++k) imu_.push_back(truth_.MeanImu(t0 + (k - 1) * dt_, t0 + k * dt_));
}

const TruthState& VoyageCache::At(TimeNs t) const {
  auto it = states_.find(t);
  if (it == states_.end()) it = states_.emplace(t, truth_.At(t)).first;
  return it->second;
}

Dataset Simulate(const Scenario& sc, const SimulationOptions& opt) {
  if (const std::string e = opt.Validate(); !e.empty()) throw std::invalid_argument(e);
  (void)ImuGradePreset(opt.imu_grade);  // fail on a bad grade before the expensive part
  return Simulate(VoyageCache(sc), opt);
}

Dataset Simulate(const VoyageCache& cache, const SimulationOptions& opt) {
  const Scenario& sc = cache.scenario();
  if (const std::string e = opt.Validate(); !e.empty()) throw std::invalid_argument(e);
  ImuGrade grade = ImuGradePreset(opt.imu_grade);
  // The scenario's error budget: terms of the realistic part switched off (in realistic and
  // calibration mode, from what is drawn and from what the data set states).
  for (const std::string& term : sc.realistic_off) SwitchOffRealisticTerm(term, &grade.realistic);
  const Truth& truth = cache.truth();
  const EarthModel& earth = truth.earth();

  const TimeNs dt = cache.dt();
  const double truth_rate = opt.truth_rate_hz > 0.0 ? opt.truth_rate_hz : sc.imu_rate_hz;
  const double ratio = sc.imu_rate_hz / truth_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0)
    throw std::invalid_argument("truth rate must divide the IMU rate");
  const long truth_every = std::lround(ratio);
  const TimeNs t0 = truth.t0();
  const long n_imu = static_cast<long>(cache.perfect_imu().size());

  Dataset d;
  DatasetInfo& info = d.info;
  info.name = sc.name + "_" + opt.imu_grade + "_s" + std::to_string(opt.seed);
  info.scenario = sc.name;
  info.description = sc.description;
  info.model = opt.model;
  info.imu_grade = grade.name;
  info.platform = Platform::kVessel;  // every scenario is a voyage
  info.seed = opt.seed;
  info.earth = sc.earth;
  if (info.earth.flat_earth && std::isnan(info.earth.flat_gravity))
    info.earth.flat_gravity = earth.Gravity(Eigen::Vector3d::Zero())(2);
  info.imu_rate_hz = sc.imu_rate_hz;
  info.imu_noise = grade.matched;
  info.gnss = sc.gnss;
  info.truth_rate_hz = truth_rate;

  // Initial estimate: the truth at t0, perturbed by its sigmas in the filter's error convention
  // (error = true - estimate; C_nb = Exp(phi_n) C_nb_est); biases start at 0 with the grade's
  // prior sigmas, the true turn-on biases being drawn from those sigmas.
  const TruthState x0 = cache.At(t0);
  InitialEstimate& ini = info.initial;
  ini.t = t0;
  ini.sigma = sc.initial_sigma;
  ini.sigma_b_g.setConstant(grade.matched.gyro_bias_sigma);
  ini.sigma_b_a.setConstant(grade.matched.accel_bias_sigma);
  {
    Rng rng(StreamSeed(sc.StreamKey(), opt.seed, kStreamInitial));
    Eigen::Vector3d dp = rng.Normal3().cwiseProduct(ini.sigma.pos);
    Eigen::Vector3d dv = rng.Normal3().cwiseProduct(ini.sigma.vel);
    Eigen::Vector3d phi = rng.Normal3().cwiseProduct(ini.sigma.att);
    if (!opt.perturb_initial) dp.setZero(), dv.setZero(), phi.setZero();
    ini.pos = earth.ToGeodetic(earth.Displace(x0.pos_llh_or_ned, -dp));
    ini.v_n = x0.v_n - dv;
    ini.q_nb = (so3::ExpQuat(Eigen::Vector3d(-phi)) * x0.q_nb).normalized();
    if (ini.q_nb.w() < 0.0) ini.q_nb.coeffs() *= -1.0;
  }

  // One IMU error model per mode, behind the same two calls.
  const bool realistic = opt.model == "realistic";
  if (realistic) {
    info.imu_unmodelled = StatedErrors(grade.realistic);
    // And the receiver's: the correlated part of each fix's sigma.
    const GnssErrorParams& ge = sc.gnss_errors;
    info.gnss.correlated_sigma_pos = ge.gm_sigma_pos;
    info.gnss.correlated_tau_pos = ge.gm_sigma_pos.isZero() ? 0.0 : ge.gm_tau_pos;
    info.gnss.correlated_sigma_vel = ge.gm_sigma_vel;
    info.gnss.correlated_tau_vel = ge.gm_sigma_vel.isZero() ? 0.0 : ge.gm_tau_vel;
  }
  // Calibration mode: the matched errors plus the terms the estimators' calibration states
  // model, as they model them; the data set states those terms' sigmas (the estimators' priors,
  // or their honest noise where not estimated).
  const bool calibration = opt.model == "calibration";
  RealisticImuParams cal_params;
  if (calibration) {
    const RealisticImuParams& r = grade.realistic;
    cal_params.gyro_scale_sigma = r.gyro_scale_sigma;
    cal_params.accel_scale_sigma = r.accel_scale_sigma;
    cal_params.gyro_misalignment_sigma = r.gyro_misalignment_sigma;
    cal_params.accel_misalignment_sigma = r.accel_misalignment_sigma;
    cal_params.gyro_g_sensitivity_sigma = r.gyro_g_sensitivity_sigma;
    info.imu_unmodelled = StatedErrors(cal_params);
  }
  const std::uint64_t imu_seed = StreamSeed(sc.StreamKey(), opt.seed, kStreamImu);
  std::unique_ptr<MatchedImuErrors> matched;
  std::unique_ptr<RealisticImuErrors> real;
  std::unique_ptr<CalibrationImuErrors> cal;
  if (realistic) {
    real = std::make_unique<RealisticImuErrors>(grade.matched, grade.realistic, NsToSeconds(dt),
                                                imu_seed);
  } else if (calibration) {
    cal = std::make_unique<CalibrationImuErrors>(grade.matched, cal_params, NsToSeconds(dt),
                                                 imu_seed);
  } else {
    matched = std::make_unique<MatchedImuErrors>(grade.matched, NsToSeconds(dt), imu_seed);
  }
  // The record of how the data were made (dataset.yaml's imu_realistic and gnss.errors).
  Provenance prov;
  prov.has_gnss_errors = true;
  prov.gnss = sc.gnss_errors;
  if (real) {
    prov.has_realistic_imu = true;
    prov.imu = grade.realistic;
    prov.drawn.gyro_scale = real->gyro_scale;
    prov.drawn.accel_scale = real->accel_scale;
    prov.drawn.gyro_misalignment = real->gyro_misalignment;
    prov.drawn.accel_misalignment = real->accel_misalignment;
    prov.drawn.accel_vertical_coupling = real->accel_vertical_coupling;
    prov.drawn.gyro_g_sensitivity = real->gyro_g_sensitivity;
  }
  if (cal) {
    prov.has_realistic_imu = true;
    prov.imu = cal_params;
    prov.drawn.gyro_scale = cal->gyro_scale;
    prov.drawn.accel_scale = cal->accel_scale;
    prov.drawn.gyro_misalignment = cal->gyro_misalignment;
    prov.drawn.accel_misalignment = cal->accel_misalignment;
    prov.drawn.accel_vertical_coupling.setZero();
    prov.drawn.gyro_g_sensitivity = cal->gyro_g_sensitivity;
  }
  if (realistic) prov.imu_faults = sc.imu_faults;
  RecordProvenance(prov, &info);
  auto apply = [&](const ImuSample& perfect) {
    return real ? real->Apply(perfect) : cal ? cal->Apply(perfect) : matched->Apply(perfect);
  };
  auto gyro_bias = [&]() -> Eigen::Vector3d {
    return real ? real->gyro_bias() : cal ? cal->gyro_bias() : matched->gyro_bias();
  };
  auto accel_bias = [&]() -> Eigen::Vector3d {
    return real ? real->accel_bias() : cal ? cal->accel_bias() : matched->accel_bias();
  };
  Rng gnss_rng(StreamSeed(sc.StreamKey(), opt.seed, kStreamGnss));
  Rng outlier_rng(StreamSeed(sc.StreamKey(), opt.seed, kStreamGnssOutliers));
  const Eigen::Vector3d& lever = sc.gnss.lever_arm_b;
  const GnssErrorParams& ge = sc.gnss_errors;

  auto truth_record = [&](const TruthState& x) {
    TruthRecord r;
    r.t = x.t;
    r.pos = earth.ToGeodetic(x.pos_llh_or_ned);
    r.v_n = x.v_n;
    r.q_nb = x.q_nb;
    r.b_g = gyro_bias();
    r.b_a = accel_bias();
    r.antenna = earth.ToGeodetic(truth.AntennaPosition(x, lever));
    return r;
  };
  d.truth.push_back(truth_record(x0));

  // GNSS epochs: t0 + offset + m / rate, m = 1, 2, ... up to the end.
  const TimeNs gnss_dt = static_cast<TimeNs>(std::llround(1e9 / sc.gnss.rate_hz));
  TimeNs t_gnss = t0 + SecondsToNs(sc.gnss.time_offset) + gnss_dt;

  d.imu.reserve(static_cast<std::size_t>(n_imu));
  // GNSS Gauss-Markov errors (realistic mode), started stationary.
  const double gnss_dt_s = NsToSeconds(gnss_dt);
  Eigen::Vector3d gm_p = Eigen::Vector3d::Zero(), gm_v = Eigen::Vector3d::Zero();
  if (realistic) {
    gm_p = ge.gm_sigma_pos.cwiseProduct(gnss_rng.Normal3());
    gm_v = ge.gm_sigma_vel.cwiseProduct(gnss_rng.Normal3());
  }
  const double a_p = std::exp(-gnss_dt_s / ge.gm_tau_pos),
               a_v = std::exp(-gnss_dt_s / ge.gm_tau_vel);
  // Further sensors: each kind's model at the truth, plus white noise from its own stream.
  struct SeriesSim {
    const SimulatedSeries* spec;
    std::unique_ptr<MeasurementModel> model;
    Rng rng;
    TimeNs dt, next;
  };
  std::vector<SeriesSim> series;
  for (const SimulatedSeries& m : sc.measurements) {
    const MeasurementKindInfo* kind = FindMeasurementKind(m.kind);
    if (!kind) throw std::invalid_argument("measurement kind '" + m.kind + "' is not registered");
    const TimeNs mdt = static_cast<TimeNs>(std::llround(1e9 / m.rate_hz));
    series.push_back({&m, kind->make(m.params),
                      Rng(StreamSeed(sc.StreamKey(), opt.seed, "measurements:" + m.kind)), mdt,
                      t0 + SecondsToNs(m.time_offset) + mdt});
    MeasurementSeries out;
    out.kind = m.kind;
    out.params = m.params;
    out.latency = m.latency;
    d.series.push_back(std::move(out));
  }
  std::vector<double> stuck_value(sc.imu_faults.size(), 0.0);  // the repeated value of each
  std::vector<bool> stuck_started(sc.imu_faults.size(), false);
  const long progress_every = std::max(1L, n_imu / 100);
  for (long k = 1; k <= n_imu; ++k) {
    const TimeNs t = t0 + k * dt;
    const ImuSample& perfect = cache.perfect_imu()[static_cast<std::size_t>(k - 1)];
    ImuSample row = apply(perfect);  // drawn for every row, so a fault changes no other row
    bool dropped = false;
    if (realistic) {
      const double t_rel = NsToSeconds(t - t0);
      for (std::size_t fi = 0; fi < sc.imu_faults.size(); ++fi) {
        const ImuFaultSpec& f = sc.imu_faults[fi];
        if (!(t_rel > f.start && t_rel <= f.start + f.duration)) continue;
        double* v = f.axis < 0 ? nullptr : (f.axis < 3 ? &row.w_b(f.axis) : &row.f_b(f.axis - 3));
        switch (f.type) {
          case ImuFaultSpec::Type::kGap:
            dropped = true;
            break;
          case ImuFaultSpec::Type::kSaturation:
            *v = std::clamp(*v, -f.range, f.range);
            break;
          case ImuFaultSpec::Type::kStuck:
            if (!stuck_started[fi]) stuck_value[fi] = *v, stuck_started[fi] = true;
            *v = stuck_value[fi];
            break;
        }
      }
    }
    if (!dropped) d.imu.push_back(row);
    for (std::size_t si = 0; si < series.size(); ++si) {
      SeriesSim& ss = series[si];
      for (; ss.next <= t; ss.next += ss.dt) {
        const TruthState& x = cache.At(ss.next - SecondsToNs(ss.spec->latency));
        NominalState xn;
        xn.nav = x.nav();
        xn.b_g = gyro_bias();
        xn.b_a = accel_bias();
        const ImuState s_true = ToImuState(earth, xn);
        // The sensor sees the true state; the rates it may need are this row's, without noise.
        const MeasurementContext c =
            MakeContext(earth, s_true, perfect.w_b + xn.b_g, perfect.f_b + xn.b_a);
        Measurement m;
        m.t = ss.next;
        const Eigen::VectorXd h = ss.model->Predict(s_true, c);
        const int n = static_cast<int>(h.size());
        m.R = Eigen::MatrixXd::Zero(n, n);
        Eigen::VectorXd noise(n);
        for (int j = 0; j < n; ++j) {
          const double sigma = ss.spec->sigma[static_cast<std::size_t>(j)];
          noise(j) = sigma * ss.rng.Normal();
          m.R(j, j) = sigma * sigma;
        }
        // Through the kind's own retraction (a heading stays within its range), which must be
        // the inverse of its innovation: an estimator then sees exactly this noise.
        m.z = ss.model->Retract(h, noise);
        const Eigen::VectorXd back = ss.model->Innovation(s_true, c, m.z, nullptr);
        Eigen::Index worst = 0;
        const double off = (back - noise).cwiseAbs().maxCoeff(&worst);
        if (!(off <= 1e-9 * (1.0 + noise.cwiseAbs().maxCoeff())))
          throw std::logic_error("measurement kind '" + ss.spec->kind +
                                 "': its Innovation does not invert its Retract (component " +
                                 std::to_string(worst + 1) + ": noise " +
                                 std::to_string(noise(worst)) + " came back as " +
                                 std::to_string(back(worst)) +
                                 "); a kind that wraps its innovation must retract the same way");
        d.series[si].rows.push_back(std::move(m));
      }
    }
    while (t_gnss <= t) {
      // Every draw is made whether or not the fix is then dropped by an outage, so outages do not
      // change the other fixes.
      const Eigen::Vector3d n_p = gnss_rng.Normal3(), n_v = gnss_rng.Normal3();
      bool outlier = false;
      Eigen::Vector3d n_o = Eigen::Vector3d::Zero();
      if (realistic) {
        gm_p = a_p * gm_p +
               std::sqrt(1.0 - a_p * a_p) * ge.gm_sigma_pos.cwiseProduct(gnss_rng.Normal3());
        gm_v = a_v * gm_v +
               std::sqrt(1.0 - a_v * a_v) * ge.gm_sigma_vel.cwiseProduct(gnss_rng.Normal3());
        // The same number of draws at every epoch, whichever shape is chosen.
        outlier = outlier_rng.Uniform() < ge.outlier_probability;
        const double u = outlier_rng.Uniform();
        const Eigen::Vector3d g = outlier_rng.Normal3();
        if (ge.outlier_range_max > 0.0) {
          // Length uniform in [min, max], direction uniform on the sphere (g / |g|, g ~ N(0, I)).
          const double len =
              ge.outlier_range_min + u * (ge.outlier_range_max - ge.outlier_range_min);
          n_o = len * g.normalized();
        } else {
          n_o = ge.outlier_size * g;
        }
      }
      const double t_rel = NsToSeconds(t_gnss - t0);
      bool in_outage = false;
      for (const auto& o : ge.outages)
        in_outage = in_outage || (t_rel >= o.first && t_rel < o.second);
      if (!in_outage) {
        // Latency: the fix stamped t_gnss measures the antenna at t_gnss - latency.
        const TimeNs t_meas = realistic ? t_gnss - SecondsToNs(ge.latency) : t_gnss;
        const TruthState& x = cache.At(t_meas);
        GnssFix f;
        f.t = t_gnss;
        Eigen::Vector3d dp = n_p.cwiseProduct(sc.gnss.sigma_pos);
        if (realistic) dp += gm_p + (outlier ? n_o : Eigen::Vector3d::Zero());
        f.pos = earth.ToGeodetic(earth.Displace(truth.AntennaPosition(x, lever), dp));
        // The receiver's reported sigma: white and correlated parts together.
        f.sigma_pos =
            realistic ? (sc.gnss.sigma_pos.cwiseAbs2() + ge.gm_sigma_pos.cwiseAbs2()).cwiseSqrt()
                      : sc.gnss.sigma_pos;
        if (sc.gnss.velocity) {
          f.has_velocity = true;
          f.v_n = truth.AntennaVelocity(x, lever) + n_v.cwiseProduct(sc.gnss.sigma_vel) +
                  (realistic ? gm_v : Eigen::Vector3d::Zero());
          f.sigma_vel =
              realistic ? (sc.gnss.sigma_vel.cwiseAbs2() + ge.gm_sigma_vel.cwiseAbs2()).cwiseSqrt()
                        : sc.gnss.sigma_vel;
        }
        d.gnss.push_back(f);
      }
      t_gnss += gnss_dt;
    }
    if (k % truth_every == 0) d.truth.push_back(truth_record(cache.At(t)));
    if (opt.progress && k % progress_every == 0)
      opt.progress(static_cast<double>(k) / static_cast<double>(n_imu));
  }
  // The truth spans the whole data set: a last row at the last IMU row if the rate missed it.
  if (!d.imu.empty() && d.truth.back().t != d.imu.back().t)
    d.truth.push_back(truth_record(cache.At(d.imu.back().t)));
  return d;
}

}  // namespace seanav::sim
