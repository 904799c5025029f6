# seanav::core: navigation maths and everything an estimator needs (states, noise and initial
# sigmas, measurement models, data sets and their files). Eigen only in its interface; never
# Ceres, the simulator or the evaluation (docs/architecture.md).
seanav_add_library(core
  SOURCES
    src/atomic_file.cc
    src/csv.cc
    src/dataset.cc
    src/earth.cc
    src/earth_model.cc
    src/gnss_measurement.cc
    src/imu_calibration.cc
    src/imu_faults.cc
    src/measurement.cc
    src/measurement_calibration.cc
    src/mechanization.cc
    src/noise.cc
    src/preintegration.cc
    src/state.cc
    src/state_layout.cc
    src/stationarity.cc
    src/trajectory_io.cc
    src/tum.cc
    src/version.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp $<BUILD_INTERFACE:seanav_yaml_reader>)
target_compile_definitions(seanav_core PRIVATE SEANAV_VERSION="${PROJECT_VERSION}")
