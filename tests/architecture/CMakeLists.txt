# The architecture's rules (docs/architecture.md), checked.

# Every include of every part is one its rules allow; and the check itself finds forbidden ones.
find_program(SEANAV_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEANAV_TEST_PYTHON)
  set(SEANAV_TEST_PYTHON python3)
endif()
add_test(NAME architecture.IncludesFollowTheDependencyRules
         COMMAND ${SEANAV_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME architecture.IncludeCheckFindsForbiddenIncludes
         COMMAND ${SEANAV_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py --self-test)

# Every public header compiles on its own: one generated source per header that includes only
# that header, built with the header's target and the project's warnings (errors in CI).
set(_seanav_header_parts core:core factors:factors solvers:solvers sim:benchmarks/sim
                         eval:benchmarks/eval bench:benchmarks/bench
                         logs:benchmarks/logs)
set(_seanav_header_targets)
foreach(_part ${_seanav_header_parts})
  string(REPLACE ":" ";" _pair ${_part})
  list(GET _pair 0 _target)
  list(GET _pair 1 _folder)
  set(_include_dir ${PROJECT_SOURCE_DIR}/${_folder}/include)
  file(GLOB_RECURSE _headers RELATIVE ${_include_dir} CONFIGURE_DEPENDS ${_include_dir}/seanav/*.h)
  set(_sources)
  foreach(_header ${_headers})
    string(MAKE_C_IDENTIFIER ${_header} _id)
    set(_source ${CMAKE_CURRENT_BINARY_DIR}/headers_alone/${_id}.cc)
    file(CONFIGURE OUTPUT ${_source} CONTENT "// Generated: ${_header} must compile on its own.\n#include \"${_header}\"\n")
    list(APPEND _sources ${_source})
  endforeach()
  add_library(seanav_headers_alone_${_target} OBJECT ${_sources})
  target_link_libraries(seanav_headers_alone_${_target} PRIVATE seanav::${_target})
  target_compile_options(seanav_headers_alone_${_target} PRIVATE ${SEANAV_WARNINGS})
  list(APPEND _seanav_header_targets seanav_headers_alone_${_target})
endforeach()
# They are part of the build; the test names the check and rebuilds them if a header changed.
add_test(NAME architecture.PublicHeadersCompileAlone
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${_seanav_header_targets})
