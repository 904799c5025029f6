# seanav: marine INS/GNSS navigation research toolkit.
# Parts and the direction of their dependencies (docs/architecture.md; never the other way):
#   core (Eigen) <- factors (Ceres) <- solvers <- benchmarks/tools (executables)
#   core <- benchmarks/sim (the simulator), core <- benchmarks/eval (the evaluation)
cmake_minimum_required(VERSION 3.21)
project(seanav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# CI (CI=true in the environment) turns warnings into errors; the code is the same either way.
if("$ENV{CI}" STREQUAL "true")
  set(_seanav_werror_default ON)
else()
  set(_seanav_werror_default OFF)
endif()
option(SEANAV_WERROR "Treat compiler warnings as errors" ${_seanav_werror_default})
option(SEANAV_BUILD_TESTS "Build the test suite" ON)
option(SEANAV_BUILD_BENCHMARKS "Build the seanav-* tools and the speed benchmarks" ON)
# libFuzzer targets of the readers (tests/fuzz, docs/testing.md); clang only, the `fuzz` preset.
option(SEANAV_FUZZ "Build the libFuzzer targets of the readers (clang)" OFF)
if(SEANAV_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SEANAV_FUZZ needs clang (libFuzzer): use the fuzz preset, or "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

# Never -march=native: Eigen's alignment must match Debian's Ceres build.
# -Wshadow=local is GCC's; clang (the fuzz preset) has no such option.
set(SEANAV_WARNINGS -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                    -Wnon-virtual-dtor)
if(SEANAV_WERROR)
  list(APPEND SEANAV_WARNINGS -Werror)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

include(GNUInstallDirs)
include(cmake/SeanavHelpers.cmake)

# The strict YAML reader that core (dataset.yaml) and sim (scenarios) share; built into them,
# never installed.
add_library(seanav_yaml_reader INTERFACE)
target_include_directories(seanav_yaml_reader INTERFACE ${PROJECT_SOURCE_DIR}/core/internal)
target_link_libraries(seanav_yaml_reader INTERFACE yaml-cpp Eigen3::Eigen)

add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(solvers)
add_subdirectory(benchmarks)  # sim and eval always (the tests use them); tools and perf if SEANAV_BUILD_BENCHMARKS
if(SEANAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEANAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installed package: find_package(seanav) gives seanav::core, seanav::factors, seanav::solvers,
# seanav::sim and seanav::eval.
include(CMakePackageConfigHelpers)
install(EXPORT seanavTargets NAMESPACE seanav::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seanav)
configure_package_config_file(cmake/seanavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/seanavConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seanav)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/seanavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/seanavConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/seanavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/seanav)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/seanav)
