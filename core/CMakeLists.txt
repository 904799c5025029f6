# seanav::core: Eigen-only maths, models, data sets. Never includes Ceres.
seanav_add_library(core
  SOURCES
    src/earth.cc
    src/earth_model.cc
    src/mechanization.cc
    src/preintegration.cc
  PUBLIC_DEPS Eigen3::Eigen)
