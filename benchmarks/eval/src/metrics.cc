#include "seanav/eval/metrics.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "seanav/core/csv.h"
#include "seanav/core/so3.h"

namespace seanav::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string TimeText(TimeNs t) { return FormatTime(t) + " s"; }

void CheckTruth(const std::vector<TruthRecord>& truth) {
  if (truth.empty()) throw std::invalid_argument("metrics: the truth is empty");
  for (std::size_t i = 1; i < truth.size(); ++i) {
    if (truth[i].t <= truth[i - 1].t) {
      throw std::invalid_argument("metrics: truth times not strictly increasing at row " +
                                  std::to_string(i) + " (t = " + TimeText(truth[i].t) + ")");
    }
  }
}

earth::Geodetic InterpolatePosition(const EarthModel& em, const earth::Geodetic& g0,
                                    const earth::Geodetic& g1, double a) {
  const Eigen::Vector3d p0 = em.FromGeodetic(g0);
  const Eigen::Vector3d p1 = em.FromGeodetic(g1);
  return em.ToGeodetic(em.Displace(p0, a * em.Difference(p1, p0)));
}

// Truth at t; the truth has been checked by CheckTruth.
TruthRecord TruthAtChecked(const std::vector<TruthRecord>& truth, TimeNs t, const EarthModel& em,
                           bool* interpolated) {
  if (t < truth.front().t || t > truth.back().t) {
    throw std::invalid_argument("metrics: epoch t = " + TimeText(t) +
                                " is outside the truth span [" + TimeText(truth.front().t) + ", " +
                                TimeText(truth.back().t) + "]");
  }
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const TruthRecord& r, TimeNs x) { return r.t < x; });
  if (it->t == t) {
    if (interpolated) *interpolated = false;
    return *it;
  }
  // t0 < t < t1: it points at r1, and it != begin() because t > truth.front().t.
  const TruthRecord& r1 = *it;
  const TruthRecord& r0 = *(it - 1);
  const double a = static_cast<double>(t - r0.t) / static_cast<double>(r1.t - r0.t);
  TruthRecord r;
  r.t = t;
  r.pos = InterpolatePosition(em, r0.pos, r1.pos, a);
  r.antenna = InterpolatePosition(em, r0.antenna, r1.antenna, a);
  r.v_n = (1.0 - a) * r0.v_n + a * r1.v_n;
  r.b_g = (1.0 - a) * r0.b_g + a * r1.b_g;
  r.b_a = (1.0 - a) * r0.b_a + a * r1.b_a;
  const Eigen::Quaterniond q0 = r0.q_nb.normalized();
  const Eigen::Quaterniond q1 = r1.q_nb.normalized();
  const Eigen::Vector3d phi = so3::LogQuat(Eigen::Quaterniond(q1 * q0.conjugate()));
  r.q_nb = (so3::ExpQuat(Eigen::Vector3d(a * phi)) * q0).normalized();
  if (interpolated) *interpolated = true;
  return r;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  std::size_t n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / static_cast<double>(n) : kNaN;
}

std::size_t CountFinite(const std::vector<double>& v) {
  return static_cast<std::size_t>(
      std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
}

double ChiSquareQuantile(double dof, double p) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

void CheckConfidence(double c) {
  if (!(c > 0.0 && c < 1.0)) {
    throw std::invalid_argument("metrics: confidence must be in (0, 1), got " + std::to_string(c));
  }
}

Summary SummarizeRuns(const std::vector<const ErrorSeries*>& runs) {
  Summary s;
  s.estimator = runs.front()->estimator;
  s.runs = runs.size();
  std::vector<double> h, d3, n, e, d, v, roll, pitch, yaw, np, nv, na;
  for (const ErrorSeries* r : runs) {
    for (const EpochError& x : r->epochs) {
      h.push_back(x.horizontal);
      d3.push_back(x.norm3d);
      n.push_back(x.dp_n(0));
      e.push_back(x.dp_n(1));
      d.push_back(x.dp_n(2));
      v.push_back(x.vel_norm);
      roll.push_back(x.roll);
      pitch.push_back(x.pitch);
      yaw.push_back(x.yaw);
      np.push_back(x.nees_pos);
      nv.push_back(x.nees_vel);
      na.push_back(x.nees_att);
    }
  }
  s.epochs = h.size();
  s.horizontal = ComputeStats(h);
  s.norm3d = ComputeStats(d3);
  s.north = ComputeStats(n);
  s.east = ComputeStats(e);
  s.down = ComputeStats(d);
  s.vel3d = ComputeStats(v);
  s.roll = ComputeStats(roll);
  s.pitch = ComputeStats(pitch);
  s.yaw = ComputeStats(yaw);
  s.mean_nees_pos = Mean(np);
  s.mean_nees_vel = Mean(nv);
  s.mean_nees_att = Mean(na);
  s.n_nees_pos = CountFinite(np);
  s.n_nees_vel = CountFinite(nv);
  s.n_nees_att = CountFinite(na);
  return s;
}

// Mean over runs of values[r][i], NaN if any is NaN; fills the fraction inside `bounds`.
template <typename Out>
void AverageOverRuns(const std::vector<std::vector<double>>& values, const Interval& bounds,
                     Out* out) {
  const std::size_t m = values.front().size();
  out->mean.assign(m, 0.0);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < m; ++i) {
    double s = 0.0;
    for (const auto& run : values) s += run[i];  // NaN propagates
    out->mean[i] = std::isfinite(s) ? s / static_cast<double>(values.size()) : kNaN;
    if (std::isfinite(out->mean[i]) && bounds.Contains(out->mean[i])) ++inside;
  }
  out->n_finite = CountFinite(out->mean);
  out->frac_inside =
      out->n_finite ? static_cast<double>(inside) / static_cast<double>(out->n_finite) : kNaN;
  out->overall_mean = Mean(out->mean);
}

// Innovations of one kind, in time order (stable for equal times).
std::vector<const Innovation*> OfKind(const std::vector<Innovation>& all, Innovation::Kind kind) {
  std::vector<const Innovation*> v;
  for (const Innovation& x : all) {
    if (x.kind == kind) v.push_back(&x);
  }
  std::stable_sort(v.begin(), v.end(),
                   [](const Innovation* a, const Innovation* b) { return a->t < b->t; });
  return v;
}

const char* KindName(Innovation::Kind kind) {
  return kind == Innovation::Kind::kPosition ? "position" : "velocity";
}

// y^T S^-1 y and the whitened S^-1/2 y (symmetric square root). Throws if S is not SPD.
double NisAndWhiten(const Innovation& x, Eigen::Vector3d* w) {
  const Eigen::Matrix3d S = 0.5 * (x.S + x.S.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  if (!S.allFinite() || !x.y.allFinite() || es.info() != Eigen::Success ||
      !(es.eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument(std::string("metrics: ") + KindName(x.kind) +
                                " innovation at t = " + TimeText(x.t) +
                                " has a covariance S that is not positive definite");
  }
  const Eigen::Vector3d u = es.eigenvectors().transpose() * x.y;
  const Eigen::Vector3d d = es.eigenvalues();
  *w = es.eigenvectors() * (u.array() / d.array().sqrt()).matrix();
  return (u.array().square() / d.array()).sum();
}

NisKindResult NisOfKind(const std::vector<Innovation>& all, Innovation::Kind kind,
                        const NisOptions& o) {
  NisKindResult r;
  r.bounds = ChiSquareAverageBounds(3, 1, o.confidence);
  std::vector<Eigen::Vector3d> w;
  double sum = 0.0;
  std::size_t inside = 0;
  for (const Innovation* x : OfKind(all, kind)) {
    if (x->rejected) ++r.rejected;
    if (x->rejected && !o.include_rejected) continue;
    Eigen::Vector3d wi;
    const double nis = NisAndWhiten(*x, &wi);
    w.push_back(wi);
    sum += nis;
    if (r.bounds.Contains(nis)) ++inside;
  }
  r.count = w.size();
  r.mean_nis = r.count ? sum / static_cast<double>(r.count) : kNaN;
  r.frac_inside = r.count ? static_cast<double>(inside) / static_cast<double>(r.count) : kNaN;
  r.whiteness = ComputeWhiteness(w, o.max_lag, o.confidence);
  return r;
}

MonteCarloNisKind AggregateNisOfKind(const std::vector<std::vector<Innovation>>& runs,
                                     Innovation::Kind kind, const NisOptions& o) {
  MonteCarloNisKind out;
  out.bounds = ChiSquareAverageBounds(3, static_cast<int>(runs.size()), o.confidence);
  std::vector<std::vector<double>> values;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::vector<const Innovation*> v = OfKind(runs[r], kind);
    if (r == 0) {
      for (const Innovation* x : v) out.t.push_back(x->t);
    } else {
      bool same = v.size() == out.t.size();
      for (std::size_t i = 0; same && i < v.size(); ++i) same = v[i]->t == out.t[i];
      if (!same) {
        throw std::invalid_argument(std::string("metrics: run ") + std::to_string(r) + " has " +
                                    KindName(kind) + " innovations at other times than run 0");
      }
    }
    std::vector<double> nis;
    for (const Innovation* x : v) {
      Eigen::Vector3d w;
      nis.push_back(x->rejected && !o.include_rejected ? kNaN : NisAndWhiten(*x, &w));
    }
    values.push_back(std::move(nis));
  }
  AverageOverRuns(values, out.bounds, &out);
  return out;
}

std::string Cell(double x, int precision) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, x);
  return buf;
}

std::string StatCell(const Stats& s, double value, int precision) {
  return s.n ? Cell(value, precision) : "-";
}

}  // namespace

TruthRecord TruthAt(const std::vector<TruthRecord>& truth, TimeNs t, const EarthModelOptions& earth,
                    bool* interpolated) {
  CheckTruth(truth);
  return TruthAtChecked(truth, t, EarthModel(earth), interpolated);
}

double Mahalanobis2(const Eigen::Vector3d& x, const Eigen::Matrix3d& P) {
  if (!P.allFinite() || !x.allFinite()) return kNaN;
  const Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (P + P.transpose()));
  if (llt.info() != Eigen::Success) return kNaN;
  return x.dot(llt.solve(x));
}

namespace {

const ErrorCovariance* CovarianceOf(const EstimateEpoch& e) {
  return e.has_covariance ? &e.P : nullptr;
}
const ErrorCovariance* CovarianceOf(const StateEstimate&) { return nullptr; }

template <typename Estimate>
ErrorSeries ErrorsAt(const Trajectory& traj, const std::vector<Estimate>& estimates,
                     const std::vector<TruthRecord>& truth, const EarthModelOptions& earth) {
  CheckTruth(truth);
  const EarthModel em(earth);
  ErrorSeries out;
  out.estimator = traj.estimator;
  out.has_velocity = traj.has_velocity;
  out.has_attitude = traj.has_attitude;
  out.antenna_positions = traj.antenna_positions;
  out.epochs.reserve(estimates.size());
  for (const Estimate& est : estimates) {
    const ErrorCovariance* P = CovarianceOf(est);
    EpochError e;
    e.t = est.t;
    const TruthRecord tr = TruthAtChecked(truth, est.t, em, &e.interpolated);
    const earth::Geodetic& true_pos = traj.antenna_positions ? tr.antenna : tr.pos;
    // dp_n = truth (-) est, in the tangent plane at the estimate (conventions, "Error states").
    e.dp_n = em.Difference(em.FromGeodetic(true_pos), em.FromGeodetic(est.pos));
    e.horizontal = e.dp_n.head<2>().norm();
    e.norm3d = e.dp_n.norm();
    e.nees_pos = P ? Mahalanobis2(e.dp_n, P->block<3, 3>(kPos, kPos)) : kNaN;
    if (traj.has_velocity) {
      e.dv_n = tr.v_n - est.v_n;
      e.vel_norm = e.dv_n.norm();
      e.nees_vel = P ? Mahalanobis2(e.dv_n, P->block<3, 3>(kVel, kVel)) : kNaN;
    } else {
      e.dv_n.setConstant(kNaN);
      e.vel_norm = kNaN;
      e.nees_vel = kNaN;
    }
    if (traj.has_attitude) {
      const Eigen::Quaterniond q_true = tr.q_nb.normalized();
      const Eigen::Quaterniond q_est = est.q_nb.normalized();
      // C_true = Exp(phi_n) C_est  =>  phi_n = Log(C_true C_est^T).
      e.phi_n = so3::LogQuat(Eigen::Quaterniond(q_true * q_est.conjugate()));
      const so3::EulerZYX<double> et = so3::EulerFromQuat(q_true);
      const so3::EulerZYX<double> ee = so3::EulerFromQuat(q_est);
      e.roll = so3::WrapAngle(et.roll - ee.roll);
      e.pitch = so3::WrapAngle(et.pitch - ee.pitch);
      e.yaw = so3::WrapAngle(et.yaw - ee.yaw);
      e.nees_att = P ? Mahalanobis2(e.phi_n, P->block<3, 3>(kAtt, kAtt)) : kNaN;
    } else {
      e.phi_n.setConstant(kNaN);
      e.roll = e.pitch = e.yaw = kNaN;
      e.nees_att = kNaN;
    }
    out.epochs.push_back(e);
  }
  return out;
}

}  // namespace

ErrorSeries ComputeErrorsAt(const Trajectory& traj, const std::vector<EstimateEpoch>& estimates,
                            const std::vector<TruthRecord>& truth, const EarthModelOptions& earth) {
  return ErrorsAt(traj, estimates, truth, earth);
}

ErrorSeries ComputeErrorsAt(const Trajectory& traj, const std::vector<StateEstimate>& estimates,
                            const std::vector<TruthRecord>& truth, const EarthModelOptions& earth) {
  return ErrorsAt(traj, estimates, truth, earth);
}

ErrorSeries ComputeErrors(const Trajectory& traj, const std::vector<TruthRecord>& truth,
                          const EarthModelOptions& earth) {
  return ComputeErrorsAt(traj, traj.epochs, truth, earth);
}

ErrorSeries ComputeDenseErrors(const Trajectory& traj, const std::vector<TruthRecord>& truth,
                               const EarthModelOptions& earth) {
  return ComputeErrorsAt(traj, traj.dense, truth, earth);
}

ErrorSeries ComputeErrors(const Trajectory& traj, const Dataset& dataset) {
  return ComputeErrorsAt(traj, traj.epochs, dataset.truth, dataset.info.earth);
}

ErrorSeries ComputeDenseErrors(const Trajectory& traj, const Dataset& dataset) {
  return ComputeErrorsAt(traj, traj.dense, dataset.truth, dataset.info.earth);
}

double Percentile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("metrics: percentile p must be in [0, 1], got " +
                                std::to_string(p));
  }
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= values.size()) return values.back();
  return values[lo] + (h - static_cast<double>(lo)) * (values[lo + 1] - values[lo]);
}

Stats ComputeStats(const std::vector<double>& values) {
  std::vector<double> a;
  a.reserve(values.size());
  double ss = 0.0;
  for (double x : values) {
    if (!std::isfinite(x)) continue;
    a.push_back(std::abs(x));
    ss += x * x;
  }
  Stats s;
  s.n = a.size();
  if (a.empty()) {
    s.rms = s.max = s.p95 = kNaN;
    return s;
  }
  s.rms = std::sqrt(ss / static_cast<double>(a.size()));
  s.max = *std::max_element(a.begin(), a.end());
  s.p95 = Percentile(std::move(a), 0.95);
  return s;
}

Summary Summarize(const ErrorSeries& errors) { return SummarizeRuns({&errors}); }

Summary Summarize(const std::vector<ErrorSeries>& runs) {
  if (runs.empty()) throw std::invalid_argument("metrics: no runs to summarize");
  std::vector<const ErrorSeries*> p;
  for (const ErrorSeries& r : runs) p.push_back(&r);
  return SummarizeRuns(p);
}

Interval ChiSquareAverageBounds(int dof, int runs, double confidence) {
  if (dof < 1 || runs < 1) {
    throw std::invalid_argument("metrics: chi-square bounds need dof >= 1 and runs >= 1, got " +
                                std::to_string(dof) + " and " + std::to_string(runs));
  }
  CheckConfidence(confidence);
  const double k = static_cast<double>(dof) * runs;
  const double alpha = 1.0 - confidence;
  return {ChiSquareQuantile(k, 0.5 * alpha) / runs, ChiSquareQuantile(k, 1.0 - 0.5 * alpha) / runs};
}

MonteCarloResult AggregateRuns(const std::vector<ErrorSeries>& runs) {
  if (runs.empty()) throw std::invalid_argument("metrics: no Monte-Carlo runs");
  MonteCarloResult out;
  out.runs = runs.size();
  for (const EpochError& e : runs.front().epochs) out.t.push_back(e.t);
  for (std::size_t r = 1; r < runs.size(); ++r) {
    const auto& ep = runs[r].epochs;
    if (ep.size() != out.t.size()) {
      throw std::invalid_argument("metrics: run " + std::to_string(r) + " has " +
                                  std::to_string(ep.size()) + " epochs, run 0 has " +
                                  std::to_string(out.t.size()));
    }
    for (std::size_t i = 0; i < ep.size(); ++i) {
      if (ep[i].t != out.t[i]) {
        throw std::invalid_argument("metrics: run " + std::to_string(r) + " epoch " +
                                    std::to_string(i) + " is at " + TimeText(ep[i].t) +
                                    ", run 0 at " + TimeText(out.t[i]));
      }
    }
  }
  out.bounds = ChiSquareAverageBounds(3, static_cast<int>(runs.size()));
  std::vector<std::vector<double>> p, v, a;
  for (const ErrorSeries& r : runs) {
    p.emplace_back();
    v.emplace_back();
    a.emplace_back();
    for (const EpochError& e : r.epochs) {
      p.back().push_back(e.nees_pos);
      v.back().push_back(e.nees_vel);
      a.back().push_back(e.nees_att);
    }
  }
  AverageOverRuns(p, out.bounds, &out.pos);
  AverageOverRuns(v, out.bounds, &out.vel);
  AverageOverRuns(a, out.bounds, &out.att);
  out.pooled = Summarize(runs);
  return out;
}

Whiteness ComputeWhiteness(const std::vector<Eigen::Vector3d>& w, int max_lag, double confidence) {
  CheckConfidence(confidence);
  Whiteness r;
  r.n = w.size();
  const int n = static_cast<int>(w.size());
  r.max_lag = std::max(0, std::min(max_lag, n - 1));
  const double z =
      boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 * (1.0 + confidence));
  r.band = n > 0 ? z / std::sqrt(static_cast<double>(n)) : kNaN;
  if (r.max_lag < 1) {
    r.frac_inside = kNaN;
    r.ljung_box.setConstant(kNaN);
    r.ljung_box_threshold = kNaN;
    r.white = false;
    return r;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : w) mean += x;
  mean /= n;
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : w) c0 += (x - mean).cwiseAbs2();
  std::size_t inside = 0;
  r.ljung_box.setZero();
  for (int l = 1; l <= r.max_lag; ++l) {
    Eigen::Vector3d cl = Eigen::Vector3d::Zero();
    for (int i = 0; i + l < n; ++i) {
      cl += (w[i] - mean).cwiseProduct(w[i + l] - mean);
    }
    const Eigen::Vector3d rl = cl.cwiseQuotient(c0);  // NaN for a constant component
    r.acf.push_back(rl);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(rl(k)) <= r.band) ++inside;
    }
    r.ljung_box += rl.cwiseAbs2() / static_cast<double>(n - l);
  }
  r.ljung_box *= static_cast<double>(n) * (n + 2.0);
  r.frac_inside = static_cast<double>(inside) / (3.0 * r.max_lag);
  r.ljung_box_threshold = ChiSquareQuantile(r.max_lag, 1.0 - (1.0 - confidence) / 3.0);
  r.white = (r.ljung_box.array() < r.ljung_box_threshold).all();  // false if any is NaN
  return r;
}

NisResult ComputeNis(const std::vector<Innovation>& innovations, const NisOptions& options) {
  NisResult r;
  r.position = NisOfKind(innovations, Innovation::Kind::kPosition, options);
  r.velocity = NisOfKind(innovations, Innovation::Kind::kVelocity, options);
  return r;
}

MonteCarloNis AggregateNis(const std::vector<std::vector<Innovation>>& runs,
                           const NisOptions& options) {
  if (runs.empty()) throw std::invalid_argument("metrics: no Monte-Carlo runs");
  MonteCarloNis r;
  r.runs = runs.size();
  r.position = AggregateNisOfKind(runs, Innovation::Kind::kPosition, options);
  r.velocity = AggregateNisOfKind(runs, Innovation::Kind::kVelocity, options);
  return r;
}

std::vector<Outage> FindOutages(const std::vector<TimeNs>& fix_times, TimeNs nominal_interval,
                                double factor) {
  if (nominal_interval <= 0) {
    throw std::invalid_argument("metrics: the nominal GNSS interval must be > 0 ns, got " +
                                std::to_string(nominal_interval));
  }
  if (!(factor > 0.0)) throw std::invalid_argument("metrics: outage factor must be > 0");
  const double threshold = factor * static_cast<double>(nominal_interval);
  std::vector<Outage> out;
  for (std::size_t i = 1; i < fix_times.size(); ++i) {
    const TimeNs dt = fix_times[i] - fix_times[i - 1];
    if (dt <= 0) {
      throw std::invalid_argument("metrics: fix times not strictly increasing at index " +
                                  std::to_string(i) + " (t = " + TimeText(fix_times[i]) + ")");
    }
    if (static_cast<double>(dt) > threshold) {
      Outage o;
      o.start = fix_times[i - 1];
      o.end = fix_times[i];
      o.duration_s = NsToSeconds(dt);
      o.max_horizontal = o.end_horizontal = kNaN;
      out.push_back(o);
    }
  }
  return out;
}

void ScoreOutages(const ErrorSeries& errors, std::vector<Outage>* outages) {
  const auto& ep = errors.epochs;
  for (std::size_t i = 1; i < ep.size(); ++i) {
    if (ep[i].t < ep[i - 1].t) {
      throw std::invalid_argument("metrics: error epochs not in time order at index " +
                                  std::to_string(i));
    }
  }
  const auto after = [&](TimeNs t) {  // first epoch with time > t
    return std::upper_bound(ep.begin(), ep.end(), t,
                            [](TimeNs x, const EpochError& e) { return x < e.t; });
  };
  const auto from = [&](TimeNs t) {  // first epoch with time >= t
    return std::lower_bound(ep.begin(), ep.end(), t,
                            [](const EpochError& e, TimeNs x) { return e.t < x; });
  };
  for (Outage& o : *outages) {
    // Strictly inside the gap: at the fix times themselves a filter's output is already updated.
    const auto first = after(o.start);
    const auto last = from(o.end);  // one past the last epoch with t < end
    o.epochs = static_cast<std::size_t>(last - first);
    o.max_horizontal = o.end_horizontal = kNaN;
    o.t_max = o.t_end_epoch = 0;
    if (o.epochs == 0) continue;
    for (auto it = first; it != last; ++it) {
      if (std::isfinite(it->horizontal) &&
          (!std::isfinite(o.max_horizontal) || it->horizontal > o.max_horizontal)) {
        o.max_horizontal = it->horizontal;
        o.t_max = it->t;
      }
    }
    o.end_horizontal = (last - 1)->horizontal;
    o.t_end_epoch = (last - 1)->t;
  }
}

std::vector<TimeNs> FixTimes(const std::vector<GnssFix>& gnss) {
  std::vector<TimeNs> t;
  t.reserve(gnss.size());
  for (const GnssFix& f : gnss) t.push_back(f.t);
  return t;
}

std::string FormatSummaryTable(const std::vector<Summary>& summaries) {
  const std::vector<std::string> head = {
      "estimator",    "h_rms_m",       "h_max_m",     "h_p95_m",  "3d_rms_m", "vel_rms_m_s",
      "roll_rms_deg", "pitch_rms_deg", "yaw_rms_deg", "nees_pos", "nees_vel", "nees_att"};
  std::vector<std::vector<std::string>> rows;
  for (const Summary& s : summaries) {
    const double d = earth::kRadToDeg;
    rows.push_back({s.estimator, StatCell(s.horizontal, s.horizontal.rms, 3),
                    StatCell(s.horizontal, s.horizontal.max, 3),
                    StatCell(s.horizontal, s.horizontal.p95, 3),
                    StatCell(s.norm3d, s.norm3d.rms, 3), StatCell(s.vel3d, s.vel3d.rms, 3),
                    StatCell(s.roll, s.roll.rms * d, 3), StatCell(s.pitch, s.pitch.rms * d, 3),
                    StatCell(s.yaw, s.yaw.rms * d, 3), Cell(s.mean_nees_pos, 2),
                    Cell(s.mean_nees_vel, 2), Cell(s.mean_nees_att, 2)});
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) {
    width[c] = head[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
  }
  std::ostringstream os;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c == 0) {
        os << cells[c] << std::string(width[c] - cells[c].size(), ' ');  // left-aligned name
      } else {
        os << "  " << std::string(width[c] - cells[c].size(), ' ') << cells[c];
      }
    }
    os << '\n';
  };
  line(head);
  std::size_t total = 0;
  for (std::size_t w : width) total += w + 2;
  os << std::string(total - 2, '-') << '\n';
  for (const auto& r : rows) line(r);
  return os.str();
}

void PrintSummaryTable(std::ostream& os, const std::vector<Summary>& summaries) {
  os << FormatSummaryTable(summaries);
}

const std::vector<std::string>& ErrorCsvColumns() {
  static const std::vector<std::string> c = {
      "t_s",           "interpolated", "dp_n_m",    "dp_e_m",    "dp_d_m",
      "dp_h_m",        "dp_3d_m",      "dv_n_m_s",  "dv_e_m_s",  "dv_d_m_s",
      "dv_3d_m_s",     "phi_n_rad",    "phi_e_rad", "phi_d_rad", "roll_err_deg",
      "pitch_err_deg", "yaw_err_deg",  "nees_pos",  "nees_vel",  "nees_att"};
  return c;
}

void WriteErrorCsv(const ErrorSeries& errors, const std::string& path) {
  CsvWriter w(path, ErrorCsvColumns());
  const double d = earth::kRadToDeg;
  for (const EpochError& e : errors.epochs) {
    w.Time(e.t).Number(e.interpolated ? 1.0 : 0.0);
    for (int k = 0; k < 3; ++k) w.Number(e.dp_n(k));
    w.Number(e.horizontal).Number(e.norm3d);
    for (int k = 0; k < 3; ++k) w.Number(e.dv_n(k));
    w.Number(e.vel_norm);
    for (int k = 0; k < 3; ++k) w.Number(e.phi_n(k));
    w.Number(e.roll * d).Number(e.pitch * d).Number(e.yaw * d);
    w.Number(e.nees_pos).Number(e.nees_vel).Number(e.nees_att);
    w.EndRow();
  }
  w.Close();
}

}  // namespace seanav::eval
