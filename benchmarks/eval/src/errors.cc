#include "seanav/eval/errors.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "common.h"
#include "seanav/core/so3.h"

namespace seanav::eval {
namespace {

using namespace internal;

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
    if (traj.has_biases) {
      e.db_g = tr.b_g - est.b_g;
      e.db_a = tr.b_a - est.b_a;
      e.nees_bg = P ? Mahalanobis2(e.db_g, P->block<3, 3>(kBg, kBg)) : kNaN;
      e.nees_ba = P ? Mahalanobis2(e.db_a, P->block<3, 3>(kBa, kBa)) : kNaN;
    } else {
      e.db_g.setConstant(kNaN);
      e.db_a.setConstant(kNaN);
      e.nees_bg = e.nees_ba = kNaN;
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

}  // namespace seanav::eval
