#pragma once

#include <string>

namespace seanav {

/// "seanav X.Y.Z (Ceres A.B.C, Eigen D.E.F)": printed by every executable's --version.
std::string VersionString();

}  // namespace seanav
