# seanav::logs: readers of real logs into the project's data set (docs/logs.md). Beside the
# simulator: the simulator makes data sets, these read them. Depends on core only.
seanav_add_library(logs
  SOURCES
    src/rtklib_pos.cc
    src/rtklib_tag.cc
  PUBLIC_DEPS seanav::core)
