#include "seanav/core/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <stdexcept>

#include "seanav/core/atomic_file.h"
#include "seanav/core/csv.h"
#include "seanav/core/earth.h"
#include "seanav/core/error_state.h"
#include "seanav/core/measurement.h"

namespace seanav {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<std::string> StateColumns() {
  return {"t_s",        "lat_deg",    "lon_deg",   "h_m",       "vn_m_s",   "ve_m_s",
          "vd_m_s",     "qw",         "qx",        "qy",        "qz",       "bg_x_rad_s",
          "bg_y_rad_s", "bg_z_rad_s", "ba_x_m_s2", "ba_y_m_s2", "ba_z_m_s2"};
}

class Writer {
 public:
  Writer(const std::string& path, const std::vector<std::string>& cols)
      : path_(path), file_(path), out_(file_.stream()) {
    for (std::size_t i = 0; i < cols.size(); ++i) out_ << (i ? "," : "") << cols[i];
    out_ << '\n';
  }
  Writer& Field(const std::string& s) {
    out_ << (first_ ? "" : ",") << s;
    first_ = false;
    return *this;
  }
  Writer& Num(double x, bool present = true) {
    return Field(present ? FormatDouble(x) : std::string());
  }
  void End() {
    out_ << '\n';
    first_ = true;
  }
  void Close() { file_.Commit(); }  // renamed into place whole (core/atomic_file.h)

 private:
  std::string path_;
  AtomicFile file_;
  std::ofstream& out_;
  bool first_ = true;
};

void State(Writer& w, const Trajectory& t, const StateEstimate& e) {
  w.Field(FormatTime(e.t)).Num(e.pos.lat * kRadToDeg).Num(e.pos.lon * kRadToDeg).Num(e.pos.h);
  for (int i = 0; i < 3; ++i) w.Num(e.v_n(i), t.has_velocity);
  w.Num(e.q_nb.w(), t.has_attitude)
      .Num(e.q_nb.x(), t.has_attitude)
      .Num(e.q_nb.y(), t.has_attitude)
      .Num(e.q_nb.z(), t.has_attitude);
  for (int i = 0; i < 3; ++i) w.Num(e.b_g(i), t.has_biases);
  for (int i = 0; i < 3; ++i) w.Num(e.b_a(i), t.has_biases);
}

const std::vector<std::string>& SigmaColumns() {
  static const std::vector<std::string> cols = {
      "sigma_n_m",       "sigma_e_m",        "sigma_d_m",        "sigma_vn_m_s",
      "sigma_ve_m_s",    "sigma_vd_m_s",     "sigma_phi_n_deg",  "sigma_phi_e_deg",
      "sigma_phi_d_deg", "sigma_bg_x_rad_s", "sigma_bg_y_rad_s", "sigma_bg_z_rad_s",
      "sigma_ba_x_m_s2", "sigma_ba_y_m_s2",  "sigma_ba_z_m_s2"};
  return cols;
}

}  // namespace

Trajectory AtBodyPoint(Trajectory t, const Eigen::Vector3d& l_b) {
  if (l_b.isZero()) return t;
  if (t.antenna_positions || !t.has_attitude)
    throw std::invalid_argument("a point of the body needs the attitude: this trajectory (" +
                                t.estimator + ") has antenna positions or no attitude");
  auto move = [&](StateEstimate* e) {
    const Eigen::Vector3d d_n = e->q_nb * l_b;
    e->pos = earth::LocalNed(e->pos).FromNed(d_n);
    return d_n;
  };
  // dp' = dp - [d_n x] phi_n (the header): P' = T P T' with T's position-attitude block -[d_n x].
  for (std::vector<EstimateEpoch>* list : {&t.epochs, &t.online}) {
    for (EstimateEpoch& e : *list) {
      const Eigen::Vector3d d_n = move(&e);
      if (!e.has_covariance) continue;
      Eigen::Matrix<double, 15, 15> T = Eigen::Matrix<double, 15, 15>::Identity();
      T.block<3, 3>(kPos, kAtt) << 0, d_n.z(), -d_n.y(), -d_n.z(), 0, d_n.x(), d_n.y(), -d_n.x(), 0;
      e.P = T * e.P * T.transpose();
    }
  }
  for (StateEstimate& e : t.dense) move(&e);
  return t;
}

void WriteEstimateCsv(const std::string& path, const Trajectory& t) {
  WriteEstimateCsv(path, t, t.epochs);
}

std::vector<std::string> CalibrationColumns(const StateLayout& layout) {
  std::vector<std::string> cols;
  for (const std::string& name : layout.CalibrationNames()) {
    const CalibrationBlockInfo* info = FindCalibrationBlock(name);
    std::string unit = info->unit;
    if (unit == "1") unit = "";
    if (unit == "(rad/s)/(m/s^2)") unit = "rad_s_per_m_s2";
    std::string elements = info->elements;
    std::size_t start = 0;
    while (start <= elements.size()) {
      std::size_t end = elements.find(',', start);
      if (end == std::string::npos) end = elements.size();
      std::string e = elements.substr(start, end - start);
      e.erase(0, e.find_first_not_of(' '));
      cols.push_back(name + "_" + e + (unit.empty() ? "" : "_" + unit));
      start = end + 1;
    }
  }
  return cols;
}

void WriteCalibrationCsv(const std::string& path, const Trajectory& t) {
  const std::vector<std::string> names = CalibrationColumns(t.layout);
  if (names.empty())
    throw std::invalid_argument("calibration.csv: the " + t.estimator +
                                " trajectory has no calibration blocks");
  std::vector<std::string> cols = {"t_s"};
  for (const std::string& c : names) cols.push_back(c);
  for (const std::string& c : names) cols.push_back("sigma_" + c);
  Writer w(path, cols);
  const Eigen::Index nc = static_cast<Eigen::Index>(names.size());
  for (const EstimateEpoch& e : t.epochs) {
    if (e.calibration.size() != nc) continue;  // an epoch without the blocks (none so far)
    w.Field(FormatTime(e.t));
    for (Eigen::Index i = 0; i < nc; ++i) w.Num(e.calibration(i));
    for (Eigen::Index i = 0; i < nc; ++i) w.Num(std::sqrt(std::max(0.0, e.calibration_P(i, i))));
    w.End();
  }
  w.Close();
}

void WriteBoundCsv(const std::string& path, const Trajectory& t) {
  std::vector<std::string> cols = {"t_s"};
  for (const char* b : {"S_", "F_", "L_"})
    for (const std::string& c : SigmaColumns()) cols.push_back(b + c);
  // With calibration blocks, each element's three bounds after the navigation's.
  const std::vector<std::string> cal = CalibrationColumns(t.layout);
  for (const char* b : {"S_sigma_", "F_sigma_", "L_sigma_"})
    for (const std::string& c : cal) cols.push_back(b + c);
  Writer w(path, cols);
  const Eigen::Index nc = static_cast<Eigen::Index>(cal.size());
  for (const BoundEpoch& e : t.bounds) {
    w.Field(FormatTime(e.t));
    for (const Vector15d* s : {&e.smoothing, &e.filtering, &e.lag})
      for (int i = 0; i < kErrorStateDim; ++i)
        w.Num((*s)(i) * (i >= kAtt && i < kAtt + 3 ? kRadToDeg : 1.0));
    for (const Eigen::VectorXd* s :
         {&e.calibration_smoothing, &e.calibration_filtering, &e.calibration_lag}) {
      if (s->size() != nc)
        throw std::invalid_argument(
            "bound.csv: an epoch's calibration bounds do not fit the layout");
      for (Eigen::Index i = 0; i < nc; ++i) w.Num((*s)(i));
    }
    w.End();
  }
  w.Close();
}

void WriteEstimateCsv(const std::string& path, const Trajectory& t,
                      const std::vector<EstimateEpoch>& epochs) {
  std::vector<std::string> cols = StateColumns();
  for (const std::string& c : SigmaColumns()) cols.push_back(c);
  Writer w(path, cols);
  for (const EstimateEpoch& e : epochs) {
    State(w, t, e);
    const Eigen::Matrix<double, 15, 1> s = e.P.diagonal().cwiseMax(0.0).cwiseSqrt();
    const bool c = e.has_covariance;
    for (int i = 0; i < 3; ++i) w.Num(s(kPos + i), c);
    for (int i = 0; i < 3; ++i) w.Num(s(kVel + i), c && t.has_velocity);
    for (int i = 0; i < 3; ++i) w.Num(s(kAtt + i) * kRadToDeg, c && t.has_attitude);
    for (int i = 0; i < 3; ++i) w.Num(s(kBg + i), c && t.has_biases);
    for (int i = 0; i < 3; ++i) w.Num(s(kBa + i), c && t.has_biases);
    w.End();
  }
  w.Close();
}

void WriteDenseCsv(const std::string& path, const Trajectory& t) {
  Writer w(path, StateColumns());
  for (const StateEstimate& e : t.dense) {
    State(w, t, e);
    w.End();
  }
  w.Close();
}

void WriteInnovationsCsv(const std::string& path, const Trajectory& t) {
  // The component names of every kind first, so a kind without names fails before writing.
  std::deque<InnovationKind> kinds(t.innovation_kinds.begin(), t.innovation_kinds.end());
  auto names = [&](const Innovation& in) -> const std::vector<std::string>& {
    for (const InnovationKind& k : kinds)
      if (k.kind == in.kind) return k.components;
    const MeasurementKindInfo* info = FindMeasurementKind(in.kind);
    if (!info)
      throw std::invalid_argument("innovations.csv: measurement kind '" + in.kind +
                                  "' has no component names (neither in the trajectory nor "
                                  "registered)");
    kinds.push_back({in.kind, info->components});
    return kinds.back().components;
  };
  for (const Innovation& in : t.innovations) {
    if (static_cast<int>(names(in).size()) != in.y.size())
      throw std::invalid_argument("innovations.csv: " + in.kind + " innovation at t = " +
                                  FormatTime(in.t) + " s has " + std::to_string(in.y.size()) +
                                  " components, its kind " + std::to_string(names(in).size()));
  }
  Writer w(path, {"t_s", "kind", "component", "y", "sigma", "nis", "rejected"});
  for (const Innovation& in : t.innovations) {
    const std::vector<std::string>& comp = names(in);
    for (int i = 0; i < in.y.size(); ++i) {
      w.Field(FormatTime(in.t)).Field(in.kind).Field(comp[static_cast<std::size_t>(i)]);
      w.Num(in.y(i)).Num(std::sqrt(std::max(0.0, in.S(i, i)))).Num(in.nis);
      w.Field(in.rejected ? "1" : "0");
      w.End();
    }
  }
  w.Close();
}

}  // namespace seanav
