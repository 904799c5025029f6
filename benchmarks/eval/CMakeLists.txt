# seanav::eval: errors against the truth, consistency (NEES, NIS, whiteness), outages, Allan
# deviation, reports. Depends on core only.
seanav_add_library(eval
  SOURCES
    src/allan.cc
    src/consistency.cc
    src/dropped.cc
    src/errors.cc
    src/outages.cc
    src/report.cc
  PUBLIC_DEPS seanav::core
  # Boost.Math (chi-square and normal quantiles) is header-only and used only inside the sources.
  PRIVATE_DEPS $<BUILD_INTERFACE:Boost::headers>)
