# seanav::solvers: estimators (filters, smoothers) behind one interface.
seanav_add_library(solvers
  SOURCES
    src/version.cc
  PUBLIC_DEPS seanav::factors)
target_compile_definitions(seanav_solvers PRIVATE SEANAV_VERSION="${PROJECT_VERSION}")
