#include <cstdio>

#include "seanav/core/earth.h"
#include "seanav/solvers/version.h"

int main() {
  const double g = seanav::earth::NormalGravityNed(0.0, 0.0)(2);
  std::printf("%s; gravity at the equator %.7f m/s^2\n", seanav::VersionString().c_str(), g);
  return (g > 9.78 && g < 9.781) ? 0 : 1;
}
