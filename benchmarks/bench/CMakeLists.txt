# seanav::bench: benchmark suites, their runs, results.json, reports, shards and baselines
# (docs/benchmarks.md). Beside the solvers, on top of sim, eval and logs (a suite's real logs);
# used by seanav-bench and the tests. Internal: built, not installed (its public headers use
# nlohmann/json).
find_package(nlohmann_json 3.10 REQUIRED)

# The simulator's version: a hash of every source file that can change a simulated data set
# (core and sim), remade whenever one of them changes.
file(GLOB_RECURSE _sim_sources CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/core/*.h ${PROJECT_SOURCE_DIR}/core/*.cc
  ${PROJECT_SOURCE_DIR}/benchmarks/sim/*.h ${PROJECT_SOURCE_DIR}/benchmarks/sim/*.cc)
list(SORT _sim_sources)
string(REPLACE ";" "\n" _sim_list "${_sim_sources}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sim_sources.txt "${_sim_list}\n")
set(_sim_version_h ${CMAKE_CURRENT_BINARY_DIR}/generated/seanav/bench/sim_version.h)
add_custom_command(OUTPUT ${_sim_version_h}
  COMMAND ${CMAKE_COMMAND} -DLIST=${CMAKE_CURRENT_BINARY_DIR}/sim_sources.txt
          -DOUT=${_sim_version_h} -P ${PROJECT_SOURCE_DIR}/cmake/HashSources.cmake
  DEPENDS ${_sim_sources} ${PROJECT_SOURCE_DIR}/cmake/HashSources.cmake
  COMMENT "Hashing the simulator's sources")

add_library(seanav_bench STATIC
  src/baselines.cc
  src/real_logs.cc
  src/results.cc
  src/runner.cc
  src/suite.cc
  ${_sim_version_h})
add_library(seanav::bench ALIAS seanav_bench)
target_include_directories(seanav_bench PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(seanav_bench
  PUBLIC seanav::solvers seanav::sim seanav::eval seanav::logs nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp seanav_yaml_reader Boost::headers)
target_compile_options(seanav_bench PRIVATE ${SEANAV_WARNINGS})
