# seanav::factors: Ceres cost functions and manifolds over core's models.
seanav_add_library(factors
  SOURCES
    src/so3_manifold.cc
  PUBLIC_DEPS seanav::core Ceres::ceres)
