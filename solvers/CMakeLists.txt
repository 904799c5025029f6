# seanav::solvers: estimators (filters, smoothers) behind one interface.
seanav_add_library(solvers
  SOURCES
    src/eskf.cc
    src/estimator.cc
    src/version.cc
  PUBLIC_DEPS seanav::factors Boost::headers)
target_compile_definitions(seanav_solvers PRIVATE SEANAV_VERSION="${PROJECT_VERSION}")
