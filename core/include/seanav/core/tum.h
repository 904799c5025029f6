// Trajectories in the TUM format (`t x y z qx qy qz qw`, one pose per line, `#` comments), the
// format of evo, the field's trajectory evaluation tool (docs/estimators.md, "TUM files"), so
// that users can score our estimates with it, without alignment: truth and estimates share one
// frame.
//
// The frame l: the local level frame NED at `origin` (x north, y east, z down, metres), exact:
// p_l = C_ne(origin) (r_e(p) - r_e(origin)), no flat-Earth approximation; over a voyage it turns
// away from the local level at the vessel by the angle of the Earth between them (1.6e-7 rad per
// m). The orientation: body b (x forward, y starboard, z down) to l, C_lb = C_ne(origin)
// C_en(p) C_nb, scalar last, qw >= 0. The time: seconds of the data set's time base (as t_s in
// the CSVs). Positions of the point the trajectory tracks (the IMU, or the antenna).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "seanav/core/dataset.h"
#include "seanav/core/earth.h"
#include "seanav/core/estimate.h"
#include "seanav/core/time.h"

namespace seanav {

/// One pose as our files hold it.
struct TumPose {
  TimeNs t = 0;
  earth::Geodetic pos;                                       ///< of the tracked point
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();  ///< body to its local level (NED)
};

/// One line of a TUM file: time (s), position in l (m), orientation b to l.
struct TumRow {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// The pose in l at `origin` (the file comment's maps).
TumRow ToTum(const TumPose& pose, const earth::Geodetic& origin);

/// Writes the poses in l at `origin`, with a header stating the frame, the origin, the point
/// (`point`, e.g. "IMU"), the time base and `note` (what the poses are; may be empty). Throws
/// DataError if the file cannot be written.
void WriteTumFile(const std::string& path, const std::vector<TumPose>& poses,
                  const earth::Geodetic& origin, const std::string& point, const std::string& note);
/// Reads a TUM file (comment and blank lines skipped). Throws DataError naming the file, the
/// line and what was expected.
std::vector<TumRow> ReadTumFile(const std::string& path);

/// The poses of a trajectory's epochs and of a data set's truth (the IMU's).
std::vector<TumPose> TumPoses(const std::vector<EstimateEpoch>& epochs);
std::vector<TumPose> TumPoses(const std::vector<TruthRecord>& truth);

}  // namespace seanav
