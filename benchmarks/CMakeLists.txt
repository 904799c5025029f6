# The bench around the estimators (docs/architecture.md): the simulator that makes data sets
# (seanav::sim) and the evaluation that scores estimates (seanav::eval), both on core only and
# beside the solvers; the seanav-* tools that drive them; the speed benchmarks.
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(logs)   # readers of real logs (RTKLIB .pos, ...)
add_subdirectory(bench)  # suites, results, reports, baselines (seanav-bench and the tests)
if(SEANAV_BUILD_BENCHMARKS)
  add_subdirectory(tools)
  add_subdirectory(perf)
endif()
