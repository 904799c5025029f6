#include "seanav/solvers/estimator.h"

#include <sstream>
#include <stdexcept>

#include "seanav/core/earth_model.h"
#include "seanav/core/so3.h"
#include "seanav/solvers/eskf.h"
#include "seanav/solvers/rts.h"

namespace seanav {
namespace {

class FilterEstimator : public Estimator {
 public:
  FilterEstimator(std::string name, FilterOptions o) : name_(std::move(name)), o_(std::move(o)) {}
  std::string name() const override { return name_; }
  Trajectory Run(const Dataset& d) const override {
    Trajectory t = RunFilter(d, o_);
    t.estimator = name_;
    return t;
  }

 private:
  std::string name_;
  FilterOptions o_;
};

class GnssOnly : public Estimator {
 public:
  std::string name() const override { return "gnss"; }
  Trajectory Run(const Dataset& d) const override {
    Trajectory t;
    t.estimator = name();
    t.antenna_positions = true;
    t.has_attitude = false;
    t.has_biases = false;
    t.has_velocity = d.info.gnss.velocity;
    for (const GnssFix& f : d.gnss) {
      EstimateEpoch e;
      e.t = f.t;
      e.pos = f.pos;
      e.v_n = f.v_n;
      e.P.block<3, 3>(kPos, kPos).diagonal() = f.sigma_pos.cwiseAbs2();
      if (f.has_velocity) e.P.block<3, 3>(kVel, kVel).diagonal() = f.sigma_vel.cwiseAbs2();
      e.has_covariance = true;
      t.epochs.push_back(e);
    }
    return t;
  }
};

using Vec15 = Eigen::Matrix<double, 15, 1>;

class Rts : public Estimator {
 public:
  explicit Rts(const EstimatorOptions& o) : opt_(o) {}
  std::string name() const override { return "rts"; }
  Trajectory Run(const Dataset& d) const override {
    FilterOptions fo = EskfOptions();
    std::vector<SmootherEpoch> rec;
    Trajectory filt = RunFilter(d, fo, &rec);
    const EarthModel earth(d.info.earth);
    std::vector<RtsEpoch<NominalState, 15>> e(rec.size());
    for (std::size_t k = 0; k < rec.size(); ++k)
      e[k] = {rec[k].predicted, rec[k].updated, rec[k].P_predicted, rec[k].P_updated, rec[k].Phi};
    // Error a [-] b and state x [+] dx in the filter's convention (true minus estimate).
    auto minus = [&](const NominalState& a, const NominalState& b) {
      return ErrorBetween(earth, a, b);
    };
    auto plus = [&](const NominalState& x, const Vec15& dx) { return Retract(earth, x, dx); };
    std::vector<NominalState> xs;
    std::vector<ErrorCovariance> Ps;
    RtsSmooth<NominalState, 15>(e, minus, plus, &xs, &Ps);
    Trajectory t;
    t.estimator = name();
    t.innovations = filt.innovations;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      t.epochs.push_back(ToEstimate(earth, xs[k], Ps[k]));
    }
    if (opt_.dense_output) Repropagate(d, xs, &t);
    return t;
  }

 private:
  // IMU-rate output: from each smoothed epoch, the mechanization with the smoothed biases up to
  // the next epoch (where the next smoothed state takes over).
  void Repropagate(const Dataset& d, const std::vector<NominalState>& xs, Trajectory* t) const {
    MechanizationOptions mo;
    mo.earth = d.info.earth;
    const EarthModel earth(d.info.earth);
    std::size_t k = 0;
    Strapdown ins(mo, xs[0].nav);
    TimeNs t_prev = d.info.initial.t;
    auto emit = [&](const NavState& s, const NominalState& b) {
      NominalState x = b;
      x.nav = s;
      t->dense.push_back(ToEstimate(earth, x));
    };
    emit(xs[0].nav, xs[0]);
    for (const ImuSample& s : d.imu) {
      ImuIncrement inc = ImuIncrement::FromSample(s, t_prev);
      TimeNs cur = t_prev;
      while (k + 1 < xs.size() && xs[k + 1].nav.t <= s.t) {
        const TimeNs te = xs[k + 1].nav.t;
        if (te > cur) {
          ImuIncrement p = inc.Part(te - cur);
          p.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
          p.dv -= xs[k].b_a * NsToSeconds(p.dt);
          ins.Step(p);
          cur = te;
        }
        ++k;
        ins.SetState(xs[k].nav);
      }
      if (s.t > cur) {
        ImuIncrement p = inc.Part(s.t - cur);
        p.dtheta -= xs[k].b_g * NsToSeconds(p.dt);
        p.dv -= xs[k].b_a * NsToSeconds(p.dt);
        ins.Step(p);
      }
      emit(ins.state(), xs[k]);
      t_prev = s.t;
    }
  }
  EstimatorOptions opt_;
};

FilterOptions WithDense(FilterOptions o, const EstimatorOptions& e) {
  o.dense_output = e.dense_output;
  return o;
}

}  // namespace

const std::vector<EstimatorInfo>& Estimators() {
  static const std::vector<EstimatorInfo> list = {
      {"ins",
       "dead reckoning from the initial estimate (the paper's INS curve), covariance propagated",
       [](const EstimatorOptions& o) {
         return std::make_unique<FilterEstimator>("ins", WithDense(InsOptions(), o));
       }},
      {"gnss", "the GNSS fixes alone (the paper's GPS curve), scored against the antenna's truth",
       [](const EstimatorOptions&) { return std::make_unique<GnssOnly>(); }},
      {"paper_ekf",
       "the paper's loosely coupled EKF: flat-Earth NED, 1 Hz position updates, P = (I - K H) P",
       [](const EstimatorOptions& o) {
         return std::make_unique<FilterEstimator>("paper_ekf", WithDense(PaperEkfOptions(), o));
       }},
      {"eskf",
       "15-state error-state EKF: WGS-84, lever arm, Joseph update, position+velocity, chi-square "
       "gate",
       [](const EstimatorOptions& o) {
         return std::make_unique<FilterEstimator>("eskf", WithDense(EskfOptions(), o));
       }},
      {"rts", "Rauch-Tung-Striebel smoother over the eskf run (closed-loop reset accounted for)",
       [](const EstimatorOptions& o) { return std::make_unique<Rts>(o); }},
  };
  return list;
}

std::unique_ptr<Estimator> MakeEstimator(const std::string& name, const EstimatorOptions& options) {
  for (const EstimatorInfo& e : Estimators())
    if (e.name == name) return e.make(options);
  std::ostringstream o;
  o << "unknown estimator '" << name << "' (known:";
  for (const EstimatorInfo& e : Estimators()) o << ' ' << e.name;
  o << ")";
  throw std::invalid_argument(o.str());
}

}  // namespace seanav
