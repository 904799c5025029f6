# seanav::solvers: estimators (filters, smoothers) behind one interface. The factor-graph
# smoothers (src/smoothers/) use Ceres through seanav::factors; the filters and rts do not.
seanav_add_library(solvers
  SOURCES
    src/aiding.cc
    src/alignment.cc
    src/dense_output.cc
    src/eskf.cc
    src/estimator.cc
    src/estimators/eskf.cc
    src/estimators/filter_estimator.cc
    src/estimators/gnss.cc
    src/estimators/ins.cc
    src/estimators/paper_ekf.cc
    src/estimators/rts.cc
    src/estimators/smoothers.cc
    src/options.cc
    src/smoothers/batch.cc
    src/smoothers/chain.cc
    src/smoothers/crlb.cc
    src/smoothers/smoother_options.cc
    src/smoothers/window.cc
  PUBLIC_DEPS seanav::core seanav::factors
  PRIVATE_DEPS $<BUILD_INTERFACE:Boost::headers>)
