# Tests mirror the parts: tests/core, factors, solvers, sim (benchmarks/sim), eval
# (benchmarks/eval), bench (benchmarks/bench), tools (the programs), install.
find_package(GTest REQUIRED)
include(GoogleTest)
# GeographicLib is an independent oracle for the Earth model; Debian ships only a Find module.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(seanav_geographiclib INTERFACE)
target_include_directories(seanav_geographiclib INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(seanav_geographiclib INTERFACE ${GeographicLib_LIBRARIES})

# Shared test helpers (numerical Jacobians, matrix matchers): header-only.
add_library(seanav_test_support INTERFACE)
target_include_directories(seanav_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(seanav_test_support INTERFACE Eigen3::Eigen GTest::gtest)

# seanav_add_test(NAME SOURCES ... DEPS ... [LABELS ...]): one gtest executable, each TEST a ctest.
function(seanav_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} seanav_test_support GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS})
  target_compile_definitions(${name} PRIVATE SEANAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(solvers)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(bench)
add_subdirectory(logs)
add_subdirectory(architecture)

# find_package(seanav) from an installed tree, in a separate project. The consumer is built with
# this build's compiler flags: libraries built with sanitizers (the sanitize preset) link only
# into programs built with them, for a user as for this test.
add_test(NAME install.FindPackageConsumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install_test -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DGENERATOR=${CMAKE_GENERATOR} "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DCONSUMER_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install.FindPackageConsumer PROPERTIES TIMEOUT 600)

# Every C++ file clang-format clean (.clang-format; fix with scripts/check_format.sh --fix).
add_test(NAME format.ClangFormat COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh ${PROJECT_SOURCE_DIR})
# The check itself fails on an unformatted file and names it (tests/scripts/check_format_test.sh).
add_test(NAME format.CheckFindsAnUnformattedFile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_format_test.sh ${PROJECT_SOURCE_DIR})

# The command-line programs end to end (help, errors, simulate -> run, seanav-paper figures).
if(SEANAV_BUILD_BENCHMARKS)
  # The tools' options file reader (benchmarks/tools/app_common.h).
  seanav_add_test(tools_options_file_test SOURCES tools/options_file_test.cc
                  DEPS seanav::core yaml-cpp Ceres::ceres Boost::program_options)
  target_include_directories(tools_options_file_test PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/tools)
  add_test(NAME tools.CommandLine
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${PROJECT_BINARY_DIR}/cli_test)
  set_tests_properties(tools.CommandLine PROPERTIES TIMEOUT 300)
  # seanav-bench sharded by GNU parallel and merged equals one run (docs/benchmarks.md).
  add_test(NAME tools.BenchShardsMergeEqualOneRun
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench_shards_test.sh ${CMAKE_BINARY_DIR}/bin
                   ${PROJECT_BINARY_DIR}/bench_shards_test ${CMAKE_CURRENT_SOURCE_DIR}/bench/shards_suite.yaml)
  set_tests_properties(tools.BenchShardsMergeEqualOneRun PROPERTIES TIMEOUT 600)
endif()
