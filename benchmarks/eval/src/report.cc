#include "seanav/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "common.h"
#include "seanav/core/csv.h"
#include "seanav/core/earth.h"

namespace seanav::eval {
namespace {

using namespace internal;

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

std::string FormatNisReport(const NisResult& nis) {
  std::ostringstream os;
  for (const NisKindResult& k : nis.kinds) {
    char buf[400];
    if (k.count == 0) {
      std::snprintf(buf, sizeof buf, "NIS %-14s no innovations used (%zu rejected by the gate)\n",
                    k.kind.c_str(), k.rejected);
    } else {
      std::snprintf(buf, sizeof buf,
                    "NIS %-14s mean %.2f (%d expected), %.1f%% inside [%.2f, %.2f], whiteness: "
                    "%.0f%% of lags in band%s, %zu rejected by the gate\n",
                    k.kind.c_str(), k.mean_nis, k.dof, 100.0 * k.frac_inside, k.bounds.lo,
                    k.bounds.hi, 100.0 * k.whiteness.frac_inside,
                    k.whiteness.white ? "" : " (Ljung-Box: not white)", k.rejected);
    }
    os << buf;
  }
  return os.str();
}

}  // namespace seanav::eval
