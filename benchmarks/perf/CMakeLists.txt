# Speed benchmarks (Google Benchmark): they print figures; no test times anything.
find_package(benchmark REQUIRED)
function(seanav_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE seanav::solvers seanav::sim seanav::factors
                        benchmark::benchmark)
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS})
endfunction()
seanav_add_benchmark(bench_mechanization bench_mechanization.cc)
seanav_add_benchmark(bench_eskf bench_eskf.cc)
target_compile_definitions(bench_eskf PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
seanav_add_benchmark(bench_preintegration bench_preintegration.cc)
seanav_add_benchmark(bench_simulator bench_simulator.cc)
target_compile_definitions(bench_simulator
                           PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
seanav_add_benchmark(bench_smoothers bench_smoothers.cc)
target_compile_definitions(bench_smoothers
                           PRIVATE SEANAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
