# seanav::sim: voyages, waves, truth, sensor error synthesis, scenarios, the simulator and its
# provenance record. Depends on core only.
seanav_add_library(sim
  SOURCES
    src/provenance.cc
    src/random.cc
    src/scenario.cc
    src/sensors.cc
    src/simulate.cc
    src/truth.cc
    src/voyage.cc
    src/waves.cc
  PUBLIC_DEPS seanav::core
  PRIVATE_DEPS yaml-cpp $<BUILD_INTERFACE:seanav_yaml_reader>)
