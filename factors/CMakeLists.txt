# seanav::factors: Ceres cost functions and manifolds over core's models.
seanav_add_library(factors
  SOURCES
    src/calibrated_measurement_factor.cc
    src/first_estimate_cost.cc
    src/imu_factor.cc
    src/marginalization_factor.cc
    src/measurement_factor.cc
    src/prior_factor.cc
    src/so3_manifold.cc
  PUBLIC_DEPS seanav::core Ceres::ceres)
