# The seanav-* programs users run (each has --help).
set(_tools seanav-earth seanav-simulate seanav-run seanav-paper seanav-allan seanav-mc seanav-bench
  seanav-import seanav-align)
foreach(_tool ${_tools})
  string(REPLACE "-" "_" _src ${_tool})
  seanav_add_executable(${_tool} SOURCES ${_src}.cc
    DEPS seanav::solvers seanav::sim seanav::eval Ceres::ceres Boost::program_options yaml-cpp)
  # Programs find data/ in the working directory, the source tree, or the installed share/seanav.
  target_compile_definitions(${_tool} PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SEANAV_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/seanav")
endforeach()
# Figures use Debian's python3 with matplotlib (the first python3 on PATH may be another one).
find_program(SEANAV_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEANAV_PLOT_PYTHON)
  set(SEANAV_PLOT_PYTHON /usr/bin/python3)
endif()
target_compile_definitions(seanav-paper PRIVATE SEANAV_PLOT_PYTHON="${SEANAV_PLOT_PYTHON}")
target_compile_definitions(seanav-allan PRIVATE SEANAV_PLOT_PYTHON="${SEANAV_PLOT_PYTHON}")
target_compile_definitions(seanav-bench PRIVATE SEANAV_PLOT_PYTHON="${SEANAV_PLOT_PYTHON}")
target_link_libraries(seanav-bench PRIVATE seanav::bench)
target_link_libraries(seanav-run PRIVATE seanav::bench)  # HasOption
install(PROGRAMS ../scripts/plot_paper.py ../scripts/plot_allan.py ../scripts/plot_bench.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/seanav/scripts)
# seanav-mc runs seeds on threads.
find_package(Threads REQUIRED)
target_link_libraries(seanav-mc PRIVATE Threads::Threads seanav::bench)
target_link_libraries(seanav-bench PRIVATE Threads::Threads)
target_link_libraries(seanav-import PRIVATE seanav::logs)
