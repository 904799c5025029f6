#include "seanav/eval/consistency.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "common.h"

namespace seanav::eval {
namespace {

using namespace internal;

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

// The kinds in the innovations, in order of first appearance.
std::vector<std::string> KindsOf(const std::vector<Innovation>& all) {
  std::vector<std::string> kinds;
  for (const Innovation& x : all)
    if (std::find(kinds.begin(), kinds.end(), x.kind) == kinds.end()) kinds.push_back(x.kind);
  return kinds;
}

// Innovations of one kind, in time order (stable for equal times); all of one dimension.
std::vector<const Innovation*> OfKind(const std::vector<Innovation>& all, const std::string& kind,
                                      int* dof) {
  std::vector<const Innovation*> v;
  *dof = 0;
  for (const Innovation& x : all) {
    if (x.kind != kind) continue;
    const int n = static_cast<int>(x.y.size());
    if (*dof == 0) *dof = n;
    if (n != *dof || x.S.rows() != n || x.S.cols() != n || n < 1)
      throw std::invalid_argument("metrics: " + kind + " innovation at t = " + TimeText(x.t) +
                                  " has y of size " + std::to_string(n) + " and S of " +
                                  std::to_string(x.S.rows()) + "x" + std::to_string(x.S.cols()) +
                                  ", the kind's first has " + std::to_string(*dof));
    v.push_back(&x);
  }
  std::stable_sort(v.begin(), v.end(),
                   [](const Innovation* a, const Innovation* b) { return a->t < b->t; });
  return v;
}

// y^T S^-1 y and the whitened S^-1/2 y (symmetric square root). Throws if S is not SPD.
double NisAndWhiten(const Innovation& x, Eigen::VectorXd* w) {
  const Eigen::MatrixXd S = 0.5 * (x.S + x.S.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  if (!S.allFinite() || !x.y.allFinite() || es.info() != Eigen::Success ||
      !(es.eigenvalues().minCoeff() > 0.0)) {
    throw std::invalid_argument("metrics: " + x.kind + " innovation at t = " + TimeText(x.t) +
                                " has a covariance S that is not positive definite");
  }
  const Eigen::VectorXd u = es.eigenvectors().transpose() * x.y;
  const Eigen::VectorXd d = es.eigenvalues();
  *w = es.eigenvectors() * (u.array() / d.array().sqrt()).matrix();
  return (u.array().square() / d.array()).sum();
}

NisKindResult NisOfKind(const std::vector<Innovation>& all, const std::string& kind,
                        const NisOptions& o) {
  NisKindResult r;
  r.kind = kind;
  const std::vector<const Innovation*> v = OfKind(all, kind, &r.dof);
  r.bounds = ChiSquareAverageBounds(r.dof, 1, o.confidence);
  std::vector<Eigen::VectorXd> w;
  double sum = 0.0;
  std::size_t inside = 0;
  for (const Innovation* x : v) {
    if (x->rejected) ++r.rejected;
    if (x->rejected && !o.include_rejected) continue;
    Eigen::VectorXd wi;
    const double nis = NisAndWhiten(*x, &wi);
    w.push_back(wi);
    sum += nis;
    if (r.bounds.Contains(nis)) ++inside;
  }
  r.count = w.size();
  r.mean_nis = r.count ? sum / static_cast<double>(r.count) : kNaN;
  r.frac_inside = r.count ? static_cast<double>(inside) / static_cast<double>(r.count) : kNaN;
  r.whiteness = ComputeWhiteness(w, o.max_lag, o.confidence);
  if (r.whiteness.dim == 0) r.whiteness.dim = r.dof;
  return r;
}

MonteCarloNisKind AggregateNisOfKind(const std::vector<std::vector<Innovation>>& runs,
                                     const std::string& kind, const NisOptions& o) {
  MonteCarloNisKind out;
  out.kind = kind;
  std::vector<std::vector<double>> values;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    int dof = 0;
    const std::vector<const Innovation*> v = OfKind(runs[r], kind, &dof);
    if (r == 0) {
      out.dof = dof;
      for (const Innovation* x : v) out.t.push_back(x->t);
    } else {
      bool same = v.size() == out.t.size() && (v.empty() || dof == out.dof);
      for (std::size_t i = 0; same && i < v.size(); ++i) same = v[i]->t == out.t[i];
      if (!same) {
        throw std::invalid_argument("metrics: run " + std::to_string(r) + " has " + kind +
                                    " innovations at other times than run 0");
      }
    }
    std::vector<double> nis;
    for (const Innovation* x : v) {
      Eigen::VectorXd w;
      nis.push_back(x->rejected && !o.include_rejected ? kNaN : NisAndWhiten(*x, &w));
    }
    values.push_back(std::move(nis));
  }
  out.bounds =
      ChiSquareAverageBounds(std::max(out.dof, 1), static_cast<int>(runs.size()), o.confidence);
  AverageOverRuns(values, out.bounds, &out);
  return out;
}

}  // namespace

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

Whiteness ComputeWhiteness(const std::vector<Eigen::VectorXd>& w, int max_lag, double confidence) {
  CheckConfidence(confidence);
  Whiteness r;
  r.n = w.size();
  r.dim = w.empty() ? 0 : static_cast<int>(w.front().size());
  for (const Eigen::VectorXd& x : w)
    if (x.size() != r.dim)
      throw std::invalid_argument("metrics: whiteness of vectors of different sizes");
  const int n = static_cast<int>(w.size());
  const int m = r.dim;
  r.max_lag = std::max(0, std::min(max_lag, n - 1));
  const double z =
      boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 * (1.0 + confidence));
  r.band = n > 0 ? z / std::sqrt(static_cast<double>(n)) : kNaN;
  r.ljung_box = Eigen::VectorXd::Constant(m, kNaN);
  if (r.max_lag < 1 || m < 1) {
    r.frac_inside = kNaN;
    r.ljung_box_threshold = kNaN;
    r.white = false;
    return r;
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(m);
  for (const Eigen::VectorXd& x : w) mean += x;
  mean /= n;
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(m);
  for (const Eigen::VectorXd& x : w) c0 += (x - mean).cwiseAbs2();
  std::size_t inside = 0;
  r.ljung_box.setZero();
  for (int l = 1; l <= r.max_lag; ++l) {
    Eigen::VectorXd cl = Eigen::VectorXd::Zero(m);
    for (int i = 0; i + l < n; ++i) {
      cl += (w[i] - mean).cwiseProduct(w[i + l] - mean);
    }
    const Eigen::VectorXd rl = cl.cwiseQuotient(c0);  // NaN for a constant component
    r.acf.push_back(rl);
    for (int k = 0; k < m; ++k) {
      if (std::abs(rl(k)) <= r.band) ++inside;
    }
    r.ljung_box += rl.cwiseAbs2() / static_cast<double>(n - l);
  }
  r.ljung_box *= static_cast<double>(n) * (n + 2.0);
  r.frac_inside = static_cast<double>(inside) / (static_cast<double>(m) * r.max_lag);
  r.ljung_box_threshold = ChiSquareQuantile(r.max_lag, 1.0 - (1.0 - confidence) / m);
  r.white = (r.ljung_box.array() < r.ljung_box_threshold).all();  // false if any is NaN
  return r;
}

const NisKindResult* NisResult::Find(const std::string& kind) const {
  for (const NisKindResult& k : kinds)
    if (k.kind == kind) return &k;
  return nullptr;
}

const MonteCarloNisKind* MonteCarloNis::Find(const std::string& kind) const {
  for (const MonteCarloNisKind& k : kinds)
    if (k.kind == kind) return &k;
  return nullptr;
}

double InnovationNegLogLikelihood(const std::vector<Innovation>& innovations, double nis_cap) {
  double nll = 0.0;
  for (const Innovation& in : innovations) {
    const Eigen::LLT<Eigen::MatrixXd> llt(in.S);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("innovation of " + in.kind + ": S is not positive definite");
    const double nis = llt.solve(in.y).dot(in.y);
    const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    nll += 0.5 * (std::min(nis, nis_cap) + log_det);
  }
  return nll;
}

NisResult ComputeNis(const std::vector<Innovation>& innovations, const NisOptions& options) {
  NisResult r;
  for (const std::string& kind : KindsOf(innovations))
    r.kinds.push_back(NisOfKind(innovations, kind, options));
  return r;
}

MonteCarloNis AggregateNis(const std::vector<std::vector<Innovation>>& runs,
                           const NisOptions& options) {
  if (runs.empty()) throw std::invalid_argument("metrics: no Monte-Carlo runs");
  MonteCarloNis r;
  r.runs = runs.size();
  for (const std::string& kind : KindsOf(runs.front()))
    r.kinds.push_back(AggregateNisOfKind(runs, kind, options));
  // A kind that run 0 lacks but another run has is a mismatch too.
  for (std::size_t k = 1; k < runs.size(); ++k)
    for (const std::string& kind : KindsOf(runs[k]))
      if (!r.Find(kind))
        throw std::invalid_argument("metrics: run " + std::to_string(k) + " has " + kind +
                                    " innovations, run 0 has none");
  return r;
}

}  // namespace seanav::eval
