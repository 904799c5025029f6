// ErrorStateFilter::Reacquire: the filter's re-acquisition after a run of rejected measurements
// of one kind (docs/estimators.md, "Re-acquisition"; FilterOptions and CommonOptions).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "../chi_square.h"
#include "seanav/core/csv.h"
#include "seanav/solvers/eskf.h"

namespace seanav {
namespace {

// Re-acquisition scales the covariance: P -> D P D with D = sqrt(s) on position and velocity,
// sqrt(min(s, attitude_cap)) on the attitude, and 1 on the biases and calibration blocks. This
// is D's diagonal, for a state of n elements.
Eigen::VectorXd NavigationScale(int n, double s, double attitude_cap) {
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  d.head<6>().setConstant(std::sqrt(s));
  d.segment<3>(kAtt).setConstant(std::sqrt(std::min(s, attitude_cap)));
  return d;
}

}  // namespace

namespace {

// The run's consistency statistic: the weighted least-squares fit of a straight line in time,
// y_k = a + b (t_k - t_last), to the run's innovations with weights R_k^-1, and its minimum
// sum of squares (chi-square with dim (n - 2) dof if the innovations differ by the
// measurements' own noise alone). The INS error changes the innovations smoothly (by its
// velocity error and, over a few seconds, negligibly by its acceleration error); an outlier
// does not fit.
template <typename Run>
double LineFitChiSquare(const Run& run) {
  const Eigen::Index m = run.back().y.size();
  const Eigen::Index n = static_cast<Eigen::Index>(run.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n * m, 2 * m);
  Eigen::VectorXd b(n * m);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& e = run[static_cast<std::size_t>(k)];
    const double tau = NsToSeconds(e.t - run.back().t);
    // Whiten by L^-1 (R = L L^T).
    const Eigen::LLT<Eigen::MatrixXd> llt(e.R);
    Eigen::MatrixXd block(m, 2 * m);
    block << Eigen::MatrixXd::Identity(m, m), tau * Eigen::MatrixXd::Identity(m, m);
    A.middleRows(k * m, m) = llt.matrixL().solve(block);
    b.segment(k * m, m) = llt.matrixL().solve(e.y);
  }
  const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(b);
  return (A * theta - b).squaredNorm();
}

}  // namespace

void ErrorStateFilter::Reacquire(const Eigen::VectorXd& y, const Eigen::MatrixXd& H,
                                 const Eigen::MatrixXd& R, const Eigen::MatrixXd* R_gain,
                                 Innovation* in) {
  std::vector<Rejected>& run = runs_[in->kind];
  run.push_back({in->t, y, R});
  // Keep the newest reacquire_after rejections within reacquire_span.
  const TimeNs span = SecondsToNs(opt_.reacquire_span);
  while (!run.empty() && (run.front().t < in->t - span ||
                          run.size() > static_cast<std::size_t>(opt_.reacquire_after)))
    run.erase(run.begin());
  if (run.size() < static_cast<std::size_t>(opt_.reacquire_after)) return;
  const int dim = static_cast<int>(y.size());
  const int dof = dim * (opt_.reacquire_after - 2);
  const double stat = LineFitChiSquare(run);
  const double limit = dof > 0 ? internal::ChiSquareQuantile(dof, opt_.reacquire_probability) : 0.0;
  if (dof > 0 && !(stat <= limit)) return;  // the run disagrees with itself: an outlier in it
  // A lockout follows an outage: the run began at least reacquire_gap after the kind's last
  // accepted measurement (or there was none). Inside a continuing stream the rejections are the
  // model's mismatch, and the run must last reacquire_lockout before it may re-acquire.
  const auto la = last_accepted_.find(in->kind);
  const TimeNs first = run_start_[in->kind];
  const bool after_outage =
      la == last_accepted_.end() || first - la->second >= SecondsToNs(opt_.reacquire_gap);
  if (!after_outage && in->t - first < SecondsToNs(opt_.reacquire_lockout)) return;
  // The scale s of the navigation covariance (P -> D P D, NavigationScale: sqrt(s) on position
  // and velocity, 1 on the biases) at which the newest innovation is typical:
  // y^T (H D P D H^T + R)^-1 y = dim. NIS falls as s grows; bisection on log s. The attitude is
  // not scaled: the drift of an INS in an outage shows in its position and velocity first, and
  // an attitude covariance grown with them lets one fix drag the heading (on harbour, a 40 m
  // lockout after a 30 s outage moved the heading 3.4 deg with the attitude scaled up to a 5 deg
  // sigma, 0.25 deg without). Only where no growth of position and velocity explains the
  // innovation (a kind that sees the attitude alone) does the attitude grow, to no sigma beyond
  // reacquire_attitude_sigma (or its own, if larger).
  const double max_att_var = P_.block<3, 3>(kAtt, kAtt).diagonal().maxCoeff();
  const double att_sigma = opt_.reacquire_attitude_sigma;
  const double attitude_only_cap =
      max_att_var > 0.0 ? std::max(1.0, att_sigma * att_sigma / max_att_var) : 1.0;
  double attitude_cap = 1.0;
  auto nis_at = [&](double scale) {
    const Eigen::MatrixXd HD = H * NavigationScale(n_, scale, attitude_cap).asDiagonal();
    const Eigen::MatrixXd S = HD * P_ * HD.transpose() + R;
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    return y.dot(llt.solve(y));
  };
  const double kMaxScale = 1e12;
  if (nis_at(kMaxScale) > dim) attitude_cap = attitude_only_cap;
  if (nis_at(kMaxScale) > dim) {
    log_.push_back("t = " + FormatTime(in->t) + " s: " + in->kind + ": " +
                   std::to_string(run.size()) +
                   " consecutive rejections agree among themselves, but no growth of the "
                   "navigation covariance explains them; not re-acquired");
    run.clear();
    return;
  }
  double lo = 0.0, hi = std::log(kMaxScale);  // log s
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (nis_at(std::exp(mid)) > dim ? lo : hi) = mid;
  }
  const double scale = std::exp(hi);
  const Eigen::VectorXd d = NavigationScale(n_, scale, attitude_cap);
  const double att_scale = std::min(scale, attitude_cap);
  P_ = d.asDiagonal() * P_ * d.asDiagonal();
  D_since_reset_ = d.cwiseProduct(D_since_reset_);
  scale_since_reset_ *= scale;
  const double nis_before = in->nis;
  *in = Innovation{in->t, in->kind, {}, {}, 0.0, false, scale};
  Apply(y, H, R, R_gain, false, in);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "t = %s s: %s re-acquired after %zu consecutive rejections %s (NIS %.1f; the "
                "run agrees among itself, line-fit chi-square %.2f <= %.2f with %d dof): "
                "position and velocity covariance scaled by %.3g, attitude by %.3g",
                FormatTime(in->t).c_str(), in->kind.c_str(), run.size(),
                after_outage ? "after an outage" : "in a continuing stream", nis_before, stat,
                limit, dof, scale, att_scale);
  log_.emplace_back(buf);
  run.clear();
}

}  // namespace seanav
