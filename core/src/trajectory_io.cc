#include "seanav/core/trajectory_io.h"

#include <cmath>
#include <fstream>

#include "seanav/core/csv.h"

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
      : path_(path), out_(path, std::ios::trunc) {
    if (!out_) throw DataError(path + ": cannot create");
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
  void Close() {
    out_.flush();
    if (!out_) throw DataError(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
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

}  // namespace

void WriteEstimateCsv(const std::string& path, const Trajectory& t) {
  std::vector<std::string> cols = StateColumns();
  for (const char* c : {"sigma_n_m", "sigma_e_m", "sigma_d_m", "sigma_vn_m_s", "sigma_ve_m_s",
                        "sigma_vd_m_s", "sigma_phi_n_deg", "sigma_phi_e_deg", "sigma_phi_d_deg",
                        "sigma_bg_x_rad_s", "sigma_bg_y_rad_s", "sigma_bg_z_rad_s",
                        "sigma_ba_x_m_s2", "sigma_ba_y_m_s2", "sigma_ba_z_m_s2"})
    cols.push_back(c);
  Writer w(path, cols);
  for (const EstimateEpoch& e : t.epochs) {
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
  Writer w(path, {"t_s", "kind", "y_n", "y_e", "y_d", "nis", "rejected"});
  for (const Innovation& in : t.innovations) {
    w.Field(FormatTime(in.t))
        .Field(in.kind == Innovation::Kind::kPosition ? "position" : "velocity");
    for (int i = 0; i < 3; ++i) w.Num(in.y(i));
    w.Num(in.nis).Field(in.rejected ? "1" : "0");
    w.End();
  }
  w.Close();
}

}  // namespace seanav
