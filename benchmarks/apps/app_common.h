// Small helpers shared by the seanav-* programs.
#pragma once

#include <string>
#include <vector>

namespace seanav::app {

/// Where data/ is looked for, in order: ./data, the source tree's data/ (for a build tree), the
/// installed share/seanav.
inline std::vector<std::string> DataDirs(const std::string& sub) {
  std::vector<std::string> d{"data/" + sub};
#ifdef SEANAV_SOURCE_DATA_DIR
  d.push_back(std::string(SEANAV_SOURCE_DATA_DIR) + "/" + sub);
#endif
#ifdef SEANAV_INSTALL_DATA_DIR
  d.push_back(std::string(SEANAV_INSTALL_DATA_DIR) + "/" + sub);
#endif
  return d;
}

}  // namespace seanav::app
