# seanav::core: Eigen-only maths, models, data sets. Never includes Ceres.
seanav_add_library(core
  SOURCES
    src/allan.cc
    src/csv.cc
    src/dataset.cc
    src/earth.cc
    src/earth_model.cc
    src/gnss_measurement.cc
    src/mechanization.cc
    src/metrics.cc
    src/preintegration.cc
    src/random.cc
    src/scenario.cc
    src/sensors.cc
    src/simulate.cc
    src/trajectory_io.cc
    src/truth.cc
    src/voyage.cc
    src/waves.cc
  PUBLIC_DEPS Eigen3::Eigen
  # Boost.Math (chi-square quantiles) is header-only and used only inside metrics.cc.
  PRIVATE_DEPS yaml-cpp $<BUILD_INTERFACE:Boost::headers>)
