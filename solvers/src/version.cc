#include "seanav/solvers/version.h"

#include <ceres/version.h>

#include <Eigen/Core>

namespace seanav {

std::string VersionString() {
  return std::string("seanav ") + SEANAV_VERSION + " (Ceres " + CERES_VERSION_STRING + ", Eigen " +
         std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + ")";
}

}  // namespace seanav
