#include "seanav/core/tum.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "seanav/core/atomic_file.h"
#include "seanav/core/csv.h"

namespace seanav {
namespace {

std::string OriginLine(double lat_deg, double lon_deg, double h) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "# origin: lat %.9f deg, lon %.9f deg, h %.3f m (WGS-84)\n",
                lat_deg, lon_deg, h);
  return buf;
}

}  // namespace

TumRow ToTum(const TumPose& pose, const earth::Geodetic& origin) {
  const Eigen::Matrix3d C_le = earth::RotationEcefFromNed(origin.lat, origin.lon).transpose();
  TumRow r;
  r.t = NsToSeconds(pose.t);
  r.p = C_le * (earth::GeodeticToEcef(pose.pos) - earth::GeodeticToEcef(origin));
  const Eigen::Matrix3d C_lb =
      C_le * earth::RotationEcefFromNed(pose.pos.lat, pose.pos.lon) * pose.q_nb.toRotationMatrix();
  r.q = Eigen::Quaterniond(C_lb).normalized();
  if (r.q.w() < 0.0) r.q.coeffs() = -r.q.coeffs();
  return r;
}

void WriteTumFile(const std::string& path, const std::vector<TumPose>& poses,
                  const earth::Geodetic& origin, const std::string& point,
                  const std::string& note) {
  AtomicFile file(path);  // appears whole or not at all
  std::ofstream& out = file.stream();
  out << "# TUM trajectory (t x y z qx qy qz qw), seanav (docs/estimators.md, \"TUM files\")\n";
  if (!note.empty()) out << "# " << note << "\n";
  out << "# frame: local level NED at the origin (x north, y east, z down, m), exact from ECEF\n"
      << OriginLine(origin.lat / earth::kDegToRad, origin.lon / earth::kDegToRad, origin.h)
      << "# orientation: body (x forward, y starboard, z down) to that frame, scalar last\n"
      << "# point: " << point << "\n"
      << "# time: s of the data set's time base (t_s of its CSVs)\n";
  for (const TumPose& p : poses) {
    const TumRow r = ToTum(p, origin);
    out << FormatTime(p.t) << ' ' << FormatDouble(r.p.x()) << ' ' << FormatDouble(r.p.y()) << ' '
        << FormatDouble(r.p.z()) << ' ' << FormatDouble(r.q.x()) << ' ' << FormatDouble(r.q.y())
        << ' ' << FormatDouble(r.q.z()) << ' ' << FormatDouble(r.q.w()) << '\n';
  }
  file.Commit();
}

std::vector<TumRow> ReadTumFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path + ": cannot open");
  std::vector<TumRow> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double v[8];
    int k = 0;
    while (k < 8 && s >> v[k]) ++k;
    std::string rest;
    if (k != 8 || (s >> rest))
      throw DataError(path + ":" + std::to_string(n) +
                      ": expected 8 numbers (t x y z qx qy qz qw), got '" + line + "'");
    TumRow r;
    r.t = v[0];
    r.p = Eigen::Vector3d(v[1], v[2], v[3]);
    r.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    if (std::abs(r.q.norm() - 1.0) > 1e-6)
      throw DataError(path + ":" + std::to_string(n) + ": the quaternion is not of unit norm");
    rows.push_back(r);
  }
  return rows;
}

std::vector<TumPose> TumPoses(const std::vector<EstimateEpoch>& epochs) {
  std::vector<TumPose> out;
  out.reserve(epochs.size());
  for (const EstimateEpoch& e : epochs) out.push_back({e.t, e.pos, e.q_nb});
  return out;
}

std::vector<TumPose> TumPoses(const std::vector<TruthRecord>& truth) {
  std::vector<TumPose> out;
  out.reserve(truth.size());
  for (const TruthRecord& r : truth) out.push_back({r.t, r.pos, r.q_nb});
  return out;
}

}  // namespace seanav
