#include "seanav/core/simulate.h"

#include <cmath>
#include <stdexcept>

#include "seanav/core/random.h"
#include "seanav/core/so3.h"

namespace seanav {

std::string SimulationOptions::Validate() const {
  if (model != "matched") {
    if (model == "realistic")
      return "--model realistic: the realistic sensor errors are not built yet (use matched)";
    return "model must be 'matched' (got '" + model + "')";
  }
  if (!(truth_rate_hz >= 0.0) || !std::isfinite(truth_rate_hz)) return "truth rate must be >= 0 Hz";
  return {};
}

Truth MakeTruth(const Scenario& sc) {
  const EarthModel earth(sc.earth);
  return Truth(sc.MakeVoyage(), sc.earth, earth.FromGeodetic(sc.earth.origin), SecondsToNs(sc.start_time));
}

Dataset Simulate(const Scenario& sc, const SimulationOptions& opt) {
  if (const std::string e = sc.Validate(); !e.empty()) throw std::invalid_argument("scenario " + sc.name + ": " + e);
  if (const std::string e = opt.Validate(); !e.empty()) throw std::invalid_argument(e);
  const ImuGrade grade = ImuGradePreset(opt.imu_grade);
  const Truth truth = MakeTruth(sc);
  const EarthModel& earth = truth.earth();

  const TimeNs dt = static_cast<TimeNs>(std::llround(1e9 / sc.imu_rate_hz));
  const double truth_rate = opt.truth_rate_hz > 0.0 ? opt.truth_rate_hz : sc.imu_rate_hz;
  const double ratio = sc.imu_rate_hz / truth_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0)
    throw std::invalid_argument("truth rate must divide the IMU rate");
  const long truth_every = std::lround(ratio);
  const TimeNs t0 = truth.t0();
  const long n_imu = static_cast<long>((truth.t_end() - t0) / dt);

  Dataset d;
  DatasetInfo& info = d.info;
  info.name = sc.name + "_" + opt.imu_grade + "_s" + std::to_string(opt.seed);
  info.scenario = sc.name;
  info.description = sc.description;
  info.model = opt.model;
  info.imu_grade = grade.name;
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
  const TruthState x0 = truth.At(t0);
  InitialEstimate& ini = info.initial;
  ini.t = t0;
  ini.sigma = sc.initial_sigma;
  ini.sigma_b_g.setConstant(grade.matched.gyro_bias_sigma);
  ini.sigma_b_a.setConstant(grade.matched.accel_bias_sigma);
  {
    Rng rng(StreamSeed(sc.name, opt.seed, kStreamInitial));
    Eigen::Vector3d dp = rng.Normal3().cwiseProduct(ini.sigma.pos);
    Eigen::Vector3d dv = rng.Normal3().cwiseProduct(ini.sigma.vel);
    Eigen::Vector3d phi = rng.Normal3().cwiseProduct(ini.sigma.att);
    if (!opt.perturb_initial) dp.setZero(), dv.setZero(), phi.setZero();
    ini.pos = earth.ToGeodetic(earth.Displace(x0.pos, -dp));
    ini.v_n = x0.v_n - dv;
    ini.q_nb = (so3::ExpQuat(Eigen::Vector3d(-phi)) * x0.q_nb).normalized();
    if (ini.q_nb.w() < 0.0) ini.q_nb.coeffs() *= -1.0;
  }

  MatchedImuErrors imu_err(grade.matched, NsToSeconds(dt), StreamSeed(sc.name, opt.seed, kStreamImu));
  Rng gnss_rng(StreamSeed(sc.name, opt.seed, kStreamGnss));
  const Eigen::Vector3d& lever = sc.gnss.lever_arm_b;

  auto truth_record = [&](const TruthState& x) {
    TruthRecord r;
    r.t = x.t;
    r.pos = earth.ToGeodetic(x.pos);
    r.v_n = x.v_n;
    r.q_nb = x.q_nb;
    r.b_g = imu_err.gyro_bias();
    r.b_a = imu_err.accel_bias();
    r.antenna = earth.ToGeodetic(truth.AntennaPosition(x, lever));
    return r;
  };
  d.truth.push_back(truth_record(x0));

  // GNSS epochs: t0 + offset + m / rate, m = 1, 2, ... up to the end.
  const TimeNs gnss_dt = static_cast<TimeNs>(std::llround(1e9 / sc.gnss.rate_hz));
  TimeNs t_gnss = t0 + SecondsToNs(sc.gnss.time_offset) + gnss_dt;

  d.imu.reserve(static_cast<std::size_t>(n_imu));
  const long progress_every = std::max(1L, n_imu / 100);
  for (long k = 1; k <= n_imu; ++k) {
    const TimeNs t_prev = t0 + (k - 1) * dt, t = t0 + k * dt;
    d.imu.push_back(imu_err.Apply(truth.MeanImu(t_prev, t)));
    while (t_gnss <= t) {
      const TruthState x = truth.At(t_gnss);
      GnssFix f;
      f.t = t_gnss;
      const Eigen::Vector3d dp = gnss_rng.Normal3().cwiseProduct(sc.gnss.sigma_pos);
      f.pos = earth.ToGeodetic(earth.Displace(truth.AntennaPosition(x, lever), dp));
      f.sigma_pos = sc.gnss.sigma_pos;
      if (sc.gnss.velocity) {
        f.has_velocity = true;
        f.v_n = truth.AntennaVelocity(x, lever) + gnss_rng.Normal3().cwiseProduct(sc.gnss.sigma_vel);
        f.sigma_vel = sc.gnss.sigma_vel;
      }
      d.gnss.push_back(f);
      t_gnss += gnss_dt;
    }
    if (k % truth_every == 0) d.truth.push_back(truth_record(truth.At(t)));
    if (opt.progress && k % progress_every == 0) opt.progress(static_cast<double>(k) / static_cast<double>(n_imu));
  }
  return d;
}

}  // namespace seanav
