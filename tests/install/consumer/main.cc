// Uses one thing of each installed target, so a missing or broken export fails to link or run.
#include <cstdio>

#include "seanav/core/earth.h"
#include "seanav/core/version.h"
#include "seanav/eval/consistency.h"
#include "seanav/eval/errors.h"
#include "seanav/eval/outages.h"
#include "seanav/eval/report.h"
#include "seanav/factors/so3_manifold.h"
#include "seanav/sim/sensors.h"
#include "seanav/solvers/estimator.h"

int main() {
  const double g = seanav::earth::NormalGravityNed(0.0, 0.0)(2);                         // core
  const seanav::factors::RightQuaternionManifold manifold;                               // factors
  const std::size_t n_estimators = seanav::Estimators().size();                          // solvers
  const double arw = seanav::sim::ImuGradePreset("industrial").matched.gyro_noise;       // sim
  const seanav::eval::Interval nees = seanav::eval::ChiSquareAverageBounds(3, 1, 0.95);  // eval
  std::printf(
      "%s; gravity at the equator %.7f m/s^2; %zu estimators; industrial ARW %.3g "
      "rad/sqrt(s); NEES 95%% [%.3f, %.3f]\n",
      seanav::VersionString().c_str(), g, n_estimators, arw, nees.lo, nees.hi);
  const bool ok = g > 9.78 && g < 9.781 && manifold.TangentSize() == 3 && n_estimators >= 5 &&
                  arw > 0.0 && nees.lo > 0.21 && nees.lo < 0.22;
  return ok ? 0 : 1;
}
