# seanav::solvers: estimators (filters, smoothers) behind one interface. Links Ceres (through
# seanav::factors) only for the solvers that need it: the filters and the RTS smoother do not.
seanav_add_library(solvers
  SOURCES
    src/eskf.cc
    src/estimator.cc
    src/estimators/eskf.cc
    src/estimators/filter_estimator.cc
    src/estimators/gnss.cc
    src/estimators/ins.cc
    src/estimators/paper_ekf.cc
    src/estimators/rts.cc
    src/options.cc
  PUBLIC_DEPS seanav::core
  PRIVATE_DEPS $<BUILD_INTERFACE:Boost::headers>)
