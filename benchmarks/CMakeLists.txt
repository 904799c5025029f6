# Executables: user-facing tools (seanav-*) and Google Benchmark programs (bench_*).
seanav_add_executable(seanav-earth SOURCES apps/seanav_earth.cc
  DEPS seanav::solvers Boost::program_options)

find_package(benchmark REQUIRED)
function(seanav_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE seanav::solvers benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS})
endfunction()
seanav_add_benchmark(bench_mechanization perf/bench_mechanization.cc)
seanav_add_benchmark(bench_preintegration perf/bench_preintegration.cc)
