# libFuzzer targets of the readers (docs/testing.md, "Fuzzing"): one <reader>_fuzz.cc each,
# built by the `fuzz` preset (SEANAV_FUZZ=ON, clang) and run by scripts/fuzz.sh. Seeds in
# seeds/<target>/, dictionaries in dict/<target>.dict (both optional).
#
# A new reader's target: write <reader>_fuzz.cc (copy rtklib_pos_fuzz.cc: write the input to a
# file with fuzz::WriteFile, call the reader in fuzz::CallReader<its documented exception>) and
# add one line below: seanav_add_fuzz_target(<reader>_fuzz DEPS <its library>).

# seanav_add_fuzz_target(NAME DEPS ...): NAME.cc linked with libFuzzer and the sanitizers.
function(seanav_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SEANAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(seanav_fuzz ${name})
endfunction()
add_custom_target(seanav_fuzz)  # every target: cmake --build --preset fuzz --target seanav_fuzz

seanav_add_fuzz_target(dataset_fuzz DEPS seanav::core seanav::sim)
seanav_add_fuzz_target(tum_fuzz DEPS seanav::core)
seanav_add_fuzz_target(yaml_reader_fuzz DEPS seanav_yaml_reader seanav::core)
seanav_add_fuzz_target(scenario_fuzz DEPS seanav::sim)
seanav_add_fuzz_target(suite_fuzz DEPS seanav::bench)
seanav_add_fuzz_target(baselines_fuzz DEPS seanav::bench)
# The options file reader is a header of the tools (app_common.h), built here without them.
seanav_add_fuzz_target(options_fuzz DEPS seanav::solvers Ceres::ceres Boost::program_options)
target_include_directories(options_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/tools)
seanav_add_fuzz_target(rtklib_pos_fuzz DEPS seanav::logs)
seanav_add_fuzz_target(rtklib_tag_fuzz DEPS seanav::logs)
seanav_add_fuzz_target(imu_csv_fuzz DEPS seanav::logs)
seanav_add_fuzz_target(import_fuzz DEPS seanav::logs)
seanav_add_fuzz_target(kfgins_fuzz DEPS seanav::logs)
