# Executables: user-facing tools (seanav-*) and Google Benchmark programs (bench_*).
seanav_add_executable(seanav-earth SOURCES apps/seanav_earth.cc
  DEPS seanav::solvers Boost::program_options)
seanav_add_executable(seanav-simulate SOURCES apps/seanav_simulate.cc
  DEPS seanav::solvers Boost::program_options)
seanav_add_executable(seanav-run SOURCES apps/seanav_run.cc
  DEPS seanav::solvers Boost::program_options)
seanav_add_executable(seanav-paper SOURCES apps/seanav_paper.cc
  DEPS seanav::solvers Boost::program_options)
seanav_add_executable(seanav-allan SOURCES apps/seanav_allan.cc
  DEPS seanav::solvers Boost::program_options)
# Figures use Debian's python3 with matplotlib (the first python3 on PATH may be another one).
find_program(SEANAV_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEANAV_PLOT_PYTHON)
  set(SEANAV_PLOT_PYTHON /usr/bin/python3)
endif()
target_compile_definitions(seanav-paper PRIVATE SEANAV_PLOT_PYTHON="${SEANAV_PLOT_PYTHON}")
target_compile_definitions(seanav-allan PRIVATE SEANAV_PLOT_PYTHON="${SEANAV_PLOT_PYTHON}")
install(PROGRAMS scripts/plot_paper.py scripts/plot_allan.py DESTINATION ${CMAKE_INSTALL_DATADIR}/seanav/scripts)
# Programs find data/ in the working directory, the source tree, or the installed share/seanav.
foreach(_app seanav-earth seanav-simulate seanav-run seanav-paper seanav-allan)
  target_compile_definitions(${_app} PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SEANAV_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/seanav")
endforeach()

find_package(benchmark REQUIRED)
function(seanav_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE seanav::solvers benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS})
endfunction()
seanav_add_benchmark(bench_mechanization perf/bench_mechanization.cc)
seanav_add_benchmark(bench_eskf perf/bench_eskf.cc)
target_compile_definitions(bench_eskf PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
seanav_add_benchmark(bench_preintegration perf/bench_preintegration.cc)
