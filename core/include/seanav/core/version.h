// The project version, for --version and recorded outputs.
#pragma once

#include <string>

namespace seanav {

/// "X.Y.Z", the project version.
const char* Version();

/// "seanav X.Y.Z (Eigen D.E.F)". The programs add the Ceres version they link
/// (benchmarks/tools/app_common.h).
std::string VersionString();

}  // namespace seanav
