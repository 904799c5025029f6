// Measurement kinds (docs/measurements.md): one model h(x) per sensor, written once, templated on
// the scalar, serving the filter (its H by seanav::Dual), the factors (their residual and
// Jacobian) and the simulator.
//
// A kind has: a name (as in innovations.csv and dataset.yaml), a dimension, component names with
// units, a full measurement covariance R per measurement, an optional innovation wrapper (a
// heading wraps at 180 deg), auxiliary inputs from the context (the GNSS velocity model needs the
// gyro rate), and a latency (a series' rows hold their stamps; a filter or factor is given each
// measurement at its time of validity, stamp minus latency).
//
// Sign conventions (docs/conventions.md): the innovation is y = z (-) h(x), with (-) the kind's
// wrapper (plain z - h by default); H = dh/dd, so that y ~ H d + noise for a true state
// x (+) d. A factor's residual is the whitened negative, R^-1/2 (h (-) z): prediction minus
// measurement.
//
// Writing a kind: a functor with kDim, a templated Predict(StateView<T>, context) and optionally
// its own Innovation(z, h, context) with the matching Retract(h, delta) (z = h (+) delta, which
// the simulator adds its noise through), wrapped in AutoDiffMeasurementModel. For example, a depth
// sensor (z down, m, in the flat NED plane) would be
//
//   struct Depth : MeasurementFunctor<1> {
//     template <typename T>
//     Eigen::Matrix<T, 1, 1> Predict(const StateView<T>& x, const MeasurementContext&) const {
//       return x.p_w.template tail<1>();
//     }
//   };
//   AutoDiffMeasurementModel<Depth> model("depth", {"depth_m"});
//
// and RegisterMeasurementKind makes it known to the data set reader, every estimator and the
// simulator (tests/solvers/measurement_kind_test.cc defines one in the test file alone).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "seanav/core/dual.h"
#include "seanav/core/earth_model.h"
#include "seanav/core/error_state.h"
#include "seanav/core/so3.h"
#include "seanav/core/state.h"
#include "seanav/core/time.h"

namespace seanav {

/// What a measurement model may read of a state, in the world frame w (ECEF, or the flat NED
/// plane), on the scalar T (double, seanav::Dual, ceres::Jet).
template <typename T>
struct StateView {
  Eigen::Matrix<T, 3, 1> p_w;   ///< IMU position in w (m)
  Eigen::Matrix<T, 3, 3> R_wb;  ///< attitude, b to w
  Eigen::Matrix<T, 3, 1> v_w;   ///< IMU velocity w.r.t. the Earth, in w (m/s)
  Eigen::Matrix<T, 3, 1> b_g;   ///< gyro bias (rad/s)
  Eigen::Matrix<T, 3, 1> b_a;   ///< accel bias (m/s^2)
};

/// The state s (+) d, d a tangent of any scalar (docs/conventions.md, smoother tangent).
template <typename T>
StateView<T> ViewOf(const ImuState& s, const Eigen::Matrix<T, kErrorStateDim, 1>& d) {
  StateView<T> x;
  x.p_w = s.p_w.cast<T>() + d.template segment<3>(tangent::kPos);
  x.R_wb = s.q_wb.toRotationMatrix().cast<T>() *
           so3::Exp(Eigen::Matrix<T, 3, 1>(d.template segment<3>(tangent::kAtt)));
  x.v_w = s.v_w.cast<T>() + d.template segment<3>(tangent::kVel);
  x.b_g = s.bias.gyro.cast<T>() + d.template segment<3>(tangent::kBg);
  x.b_a = s.bias.accel.cast<T>() + d.template segment<3>(tangent::kBa);
  return x;
}
StateView<double> ViewOf(const ImuState& s);

/// The constants a model reads at one measurement; never differentiated.
struct MeasurementContext {
  bool flat = false;  ///< w is the flat NED plane (else ECEF)
  /// The local level frame n at the linearization point's position, from w: C_ne (ECEF) or I.
  /// Fixed for the evaluation, so its turn with the state's position (of order 1/R) is left out.
  Eigen::Matrix3d C_nw = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_ie_w = Eigen::Vector3d::Zero();  ///< Earth rate in w (rad/s); 0 in flat Earth
  /// Auxiliary inputs: the gyro rate (rad/s) and specific force (m/s^2) over the IMU interval
  /// ending at the measurement time, with `bias_removed` already subtracted. A filter removes
  /// its bias estimate while propagating and says so here; a smoother passes the raw rates and a
  /// zero bias. A model computes the rate at a state x as w_ib_b - (x.b_g - bias_removed.gyro).
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_b = Eigen::Vector3d::Zero();
  /// The covariance of the white noise in w_ib_b and f_b ((rad/s)^2, (m/s^2)^2): one IMU row's
  /// rate carries the sensor's white noise, its density squared over the row's interval. A model
  /// that reads the rates has that much more noise in its prediction (InputNoiseCovariance).
  /// Zero: inputs taken as noise-free (MakeContext's default).
  Eigen::Matrix3d w_ib_b_cov = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d f_b_cov = Eigen::Matrix3d::Zero();
  ImuBias bias_removed;
  /// The Earth model, for models that need geodetic quantities (never null when a library
  /// caller builds the context with MakeContext).
  const EarthModel* earth = nullptr;
};

/// The context at a state: C_nw at its position, the Earth rate, the given IMU rates (with the
/// bias already removed from them).
MeasurementContext MakeContext(const EarthModel& earth, const ImuState& s,
                               const Eigen::Vector3d& w_ib_b = Eigen::Vector3d::Zero(),
                               const Eigen::Vector3d& f_b = Eigen::Vector3d::Zero(),
                               const ImuBias& bias_removed = {});

/// The context's input covariances (w_ib_b_cov, f_b_cov) for rates from one IMU row of dt s
/// with white-noise densities gyro_noise (rad/s/sqrt(Hz)) and accel_noise (m/s^2/sqrt(Hz)):
/// density^2 / dt on each axis. Leaves c unchanged for dt <= 0.
void SetInputNoise(double gyro_noise, double accel_noise, double dt, MeasurementContext* c);

/// One measurement: value and full covariance, at its time of validity.
struct Measurement {
  /// ns: the time of validity when given to a filter or factor; in MeasurementSeries::rows the
  /// stamp (validity = stamp - the series' latency).
  TimeNs t = 0;
  Eigen::VectorXd z;  ///< in the kind's measurement space (Predict's output)
  Eigen::MatrixXd R;  ///< covariance of the innovation components (units of components())
};

/// The type-erased model every estimator calls.
class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  virtual const std::string& kind() const = 0;
  virtual int dim() const = 0;
  /// One name per innovation component, with its unit ("n_m", "heading_rad").
  virtual const std::vector<std::string>& components() const = 0;
  /// h(s), in the kind's measurement space (what a perfect sensor would give; the simulator's
  /// entry).
  virtual Eigen::VectorXd Predict(const ImuState& s, const MeasurementContext& c) const = 0;
  /// y = z (-) h(s) and, if H is given, H = dh/dd (dim x 15) with respect to the smoother
  /// tangent at s. Throws std::invalid_argument if z has the wrong size.
  virtual Eigen::VectorXd Innovation(const ImuState& s, const MeasurementContext& c,
                                     const Eigen::VectorXd& z, Eigen::MatrixXd* H) const = 0;
  /// The filter's view: y and H = dh/ddx with respect to the filter's error state at x. The
  /// default evaluates Innovation at ToImuState(x) and chains H with TangentFromFilterJacobian
  /// (core/state.h); a kind with an analytic filter Jacobian overrides it.
  virtual Eigen::VectorXd FilterInnovation(const EarthModel& earth, const NominalState& x,
                                           const MeasurementContext& c, const Eigen::VectorXd& z,
                                           Eigen::MatrixXd* H) const;
  /// z = h (+) delta: the measurement a sensor reporting h with error delta (in the innovation
  /// components) gives, in the kind's own representation. The inverse of Innovation's (-), so
  /// Innovation(z) = delta; the simulator adds its noise through it. Default h + delta; a kind
  /// whose Innovation wraps (a heading) keeps z in its range here.
  virtual Eigen::VectorXd Retract(const Eigen::VectorXd& h, const Eigen::VectorXd& delta) const {
    return h + delta;
  }
  /// Whether h reads the GNSS antenna's lever arm (the kinds of one antenna: gnss_position,
  /// gnss_velocity), so that the lever_arm calibration block corrects it.
  virtual bool ReadsLeverArm() const { return false; }
  /// Innovation with the lever arm corrected by dl_b (m, in b: the lever_arm block, added to the
  /// series' own), and H (dim x 18) = dh/d[d; dl_b]. A kind that reads no lever arm gives
  /// Innovation's y and H with three zero columns.
  virtual Eigen::VectorXd InnovationWithLeverArm(const ImuState& s, const MeasurementContext& c,
                                                 const Eigen::VectorXd& z,
                                                 const Eigen::Vector3d& dl_b,
                                                 Eigen::MatrixXd* H) const;
};

namespace internal {
/// A functor that reads the lever arm has Predict(x, c, dl_b) beside Predict(x, c).
template <class F, class = void>
struct ReadsLeverArm : std::false_type {};
template <class F>
struct ReadsLeverArm<
    F, std::void_t<decltype(std::declval<const F&>().Predict(
           std::declval<const StateView<double>&>(), std::declval<const MeasurementContext&>(),
           std::declval<const Eigen::Vector3d&>()))>> : std::true_type {};
}  // namespace internal

/// Base of a kind's functor: its dimension and the default innovation z - h. A functor hides
/// Innovation with its own to wrap angles or change frames.
template <int Dim>
struct MeasurementFunctor {
  static constexpr int kDim = Dim;
  template <typename T>
  Eigen::Matrix<T, Dim, 1> Innovation(const Eigen::Matrix<double, Dim, 1>& z,
                                      const Eigen::Matrix<T, Dim, 1>& h,
                                      const MeasurementContext&) const {
    return z.template cast<T>() - h;
  }
  /// z = h (+) delta, the inverse of Innovation (MeasurementModel::Retract). A functor that hides
  /// Innovation to wrap an angle hides this too, so that z stays in the angle's range.
  Eigen::Matrix<double, Dim, 1> Retract(const Eigen::Matrix<double, Dim, 1>& h,
                                        const Eigen::Matrix<double, Dim, 1>& delta) const {
    return h + delta;
  }
};

/// A model from a functor F (MeasurementFunctor's interface): y and H by seanav::Dual through
/// F::Predict and F::Innovation at s (+) d, d = 0.
template <class F>
class AutoDiffMeasurementModel : public MeasurementModel {
 public:
  static constexpr int kDim = F::kDim;
  AutoDiffMeasurementModel(std::string kind, std::vector<std::string> components, F f = F())
      : kind_(std::move(kind)), components_(std::move(components)), f_(std::move(f)) {
    if (static_cast<int>(components_.size()) != kDim)
      throw std::invalid_argument("measurement kind " + kind_ + ": " +
                                  std::to_string(components_.size()) + " component names for " +
                                  std::to_string(kDim) + " components");
  }
  const std::string& kind() const override { return kind_; }
  int dim() const override { return kDim; }
  const std::vector<std::string>& components() const override { return components_; }
  const F& functor() const { return f_; }

  Eigen::VectorXd Predict(const ImuState& s, const MeasurementContext& c) const override {
    return f_.Predict(ViewOf(s), c);
  }

  Eigen::VectorXd Innovation(const ImuState& s, const MeasurementContext& c,
                             const Eigen::VectorXd& z, Eigen::MatrixXd* H) const override {
    if (z.size() != kDim)
      throw std::invalid_argument("measurement kind " + kind_ + ": z has " +
                                  std::to_string(z.size()) + " components, expected " +
                                  std::to_string(kDim));
    const Eigen::Matrix<double, kDim, 1> zf = z;
    if (!H) {
      const StateView<double> x = ViewOf(s);
      return f_.Innovation(zf, f_.Predict(x, c), c);
    }
    using D = Dual<kErrorStateDim>;
    Eigen::Matrix<D, kErrorStateDim, 1> d;
    for (int i = 0; i < kErrorStateDim; ++i) d(i) = D(0.0, i);
    const StateView<D> x = ViewOf<D>(s, d);
    const Eigen::Matrix<D, kDim, 1> y = f_.Innovation(zf, f_.Predict(x, c), c);
    Eigen::VectorXd out(kDim);
    H->resize(kDim, kErrorStateDim);
    for (int r = 0; r < kDim; ++r) {
      out(r) = y(r).a;
      H->row(r) = -y(r).v.transpose();  // y = z (-) h: dh/dd = -dy/dd
    }
    return out;
  }

  Eigen::VectorXd Retract(const Eigen::VectorXd& h, const Eigen::VectorXd& delta) const override {
    if (h.size() != kDim || delta.size() != kDim)
      throw std::invalid_argument(
          "measurement kind " + kind_ + ": Retract of " + std::to_string(h.size()) + " and " +
          std::to_string(delta.size()) + " components, expected " + std::to_string(kDim));
    return f_.Retract(Eigen::Matrix<double, kDim, 1>(h), Eigen::Matrix<double, kDim, 1>(delta));
  }

  bool ReadsLeverArm() const override { return internal::ReadsLeverArm<F>::value; }

  Eigen::VectorXd InnovationWithLeverArm(const ImuState& s, const MeasurementContext& c,
                                         const Eigen::VectorXd& z, const Eigen::Vector3d& dl_b,
                                         Eigen::MatrixXd* H) const override {
    if constexpr (!internal::ReadsLeverArm<F>::value) {
      return MeasurementModel::InnovationWithLeverArm(s, c, z, dl_b, H);
    } else {
      if (z.size() != kDim)
        throw std::invalid_argument("measurement kind " + kind_ + ": z has " +
                                    std::to_string(z.size()) + " components, expected " +
                                    std::to_string(kDim));
      const Eigen::Matrix<double, kDim, 1> zf = z;
      if (!H) return f_.Innovation(zf, f_.Predict(ViewOf(s), c, dl_b), c);
      constexpr int kN = kErrorStateDim + 3;
      using D = Dual<kN>;
      Eigen::Matrix<D, kErrorStateDim, 1> d;
      for (int i = 0; i < kErrorStateDim; ++i) d(i) = D(0.0, i);
      Eigen::Matrix<D, 3, 1> dl;
      for (int i = 0; i < 3; ++i) dl(i) = D(dl_b(i), kErrorStateDim + i);
      const Eigen::Matrix<D, kDim, 1> y = f_.Innovation(zf, f_.Predict(ViewOf<D>(s, d), c, dl), c);
      Eigen::VectorXd out(kDim);
      H->resize(kDim, kN);
      for (int r = 0; r < kDim; ++r) {
        out(r) = y(r).a;
        H->row(r) = -y(r).v.transpose();
      }
      return out;
    }
  }

 private:
  std::string kind_;
  std::vector<std::string> components_;
  F f_;
};

// ---- The registry of kinds ----------------------------------------------------------------

/// Named parameters of a measurement series (dataset.yaml), e.g. "lever_arm_m": [1, 0, -5].
using MeasurementParams = std::map<std::string, std::vector<double>>;

/// What the data set reader, the estimators and the simulator know of a kind.
struct MeasurementKindInfo {
  std::string kind;         ///< e.g. "gnss_position"
  std::string description;  ///< one line, with the frame and units of z
  int dim = 0;
  std::vector<std::string> components;  ///< names with units, as the model's
  /// Makes the model for one series from its parameters; throws std::invalid_argument for a
  /// missing or bad parameter (name it).
  std::function<std::unique_ptr<MeasurementModel>(const MeasurementParams&)> make;
};

/// Adds a kind (one line per kind; built-in kinds are registered by core). Throws
/// std::invalid_argument if the name is taken or the info is incomplete. Not thread-safe:
/// register before running estimators.
void RegisterMeasurementKind(MeasurementKindInfo info);
/// Throws std::invalid_argument naming the kind, the parameter and the allowed names if `p` has
/// a parameter not in `allowed` (a misspelt name must not be ignored).
void CheckParameterNames(const std::string& kind, const MeasurementParams& p,
                         const std::vector<std::string>& allowed);

/// The registration of a kind written as a functor F (a MeasurementFunctor<Dim>): the dimension
/// is F::kDim, the model AutoDiffMeasurementModel<F> with these component names, so the name and
/// the components are written once. `make_functor` builds F from a series' parameters and
/// refuses bad ones (CheckParameterNames); without it the kind takes no parameters and F is
/// default-constructed. Throws std::invalid_argument if the component count is not F::kDim.
template <class F>
MeasurementKindInfo MeasurementKindOf(
    std::string kind, std::string description, std::vector<std::string> components,
    std::function<F(const MeasurementParams&)> make_functor = nullptr) {
  if (static_cast<int>(components.size()) != F::kDim)
    throw std::invalid_argument("measurement kind " + kind + ": " +
                                std::to_string(components.size()) + " component names for " +
                                std::to_string(F::kDim) + " components");
  MeasurementKindInfo info;
  info.kind = kind;
  info.description = std::move(description);
  info.dim = F::kDim;
  info.components = components;
  info.make = [kind, components,
               make_functor](const MeasurementParams& p) -> std::unique_ptr<MeasurementModel> {
    if (!make_functor) {
      CheckParameterNames(kind, p, {});
      return std::make_unique<AutoDiffMeasurementModel<F>>(kind, components);
    }
    return std::make_unique<AutoDiffMeasurementModel<F>>(kind, components, make_functor(p));
  };
  return info;
}

/// RegisterMeasurementKind(MeasurementKindOf<F>(...)): a kind written as a functor, in one line.
template <class F>
void RegisterMeasurementKind(std::string kind, std::string description,
                             std::vector<std::string> components,
                             std::function<F(const MeasurementParams&)> make_functor = nullptr) {
  RegisterMeasurementKind(MeasurementKindOf<F>(std::move(kind), std::move(description),
                                               std::move(components), std::move(make_functor)));
}

/// The kind of that name, or nullptr.
const MeasurementKindInfo* FindMeasurementKind(const std::string& kind);
/// Every registered kind, built-in first, in registration order.
std::vector<const MeasurementKindInfo*> MeasurementKinds();

/// The innovation covariance (dim x dim) that the context's noisy inputs add to a measurement
/// of `model` at s: J_w w_ib_b_cov J_w^T + J_f f_b_cov J_f^T, with J the innovation's
/// derivatives with respect to c.w_ib_b and c.f_b (central differences of Innovation; exact for
/// a model linear in them). A GNSS velocity's lever-arm term R_wb (w x l) carries the gyro's
/// white noise times the lever arm: at consumer grade (2.9e-3 rad/s per 100 Hz row) and 8 m,
/// 2.3 cm/s against a 5 cm/s fix. Zero when both input covariances are zero. Every estimator
/// adds it to the measurement's R (docs/measurements.md, "Noisy inputs").
Eigen::MatrixXd InputNoiseCovariance(const MeasurementModel& model, const ImuState& s,
                                     const MeasurementContext& c, const Eigen::VectorXd& z);

}  // namespace seanav
