#include "seanav/core/version.h"

#include <Eigen/Core>

namespace seanav {

const char* Version() { return SEANAV_VERSION; }

std::string VersionString() {
  return std::string("seanav ") + SEANAV_VERSION + " (Eigen " +
         std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION) + ")";
}

}  // namespace seanav
