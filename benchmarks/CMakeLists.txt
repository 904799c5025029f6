# Executables: user-facing tools (seanav-*) and Google Benchmark programs (bench_*).
seanav_add_executable(seanav-earth SOURCES apps/seanav_earth.cc
  DEPS seanav::solvers Boost::program_options)
