# seanav::logs: readers of real logs into the project's data set (docs/logs.md). Beside the
# simulator: the simulator makes data sets, these read them. Depends on core only.
seanav_add_library(logs
  SOURCES
    src/gnss_timing.cc
    src/imu_csv.cc
    src/import.cc
    src/kfgins.cc
    src/kfgins_config.cc
    src/rtklib_pos.cc
    src/rtklib_tag.cc
  PUBLIC_DEPS seanav::core
  PRIVATE_DEPS yaml-cpp $<BUILD_INTERFACE:seanav_yaml_reader>)
