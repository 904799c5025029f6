# seanav_add_library(NAME SOURCES ... PUBLIC_DEPS ... [PRIVATE_DEPS ...]): one library per folder, exported as seanav::NAME,
# public headers under <folder>/include/seanav/<NAME>/.
function(seanav_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(seanav_${name} ${ARG_SOURCES})
  add_library(seanav::${name} ALIAS seanav_${name})
  set_target_properties(seanav_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME seanav_${name}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(seanav_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(seanav_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(seanav_${name} PRIVATE ${SEANAV_WARNINGS})
  target_compile_features(seanav_${name} PUBLIC cxx_std_17)
  install(TARGETS seanav_${name} EXPORT seanavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# seanav_add_executable(NAME SOURCES ... DEPS ...): a user-facing program, installed to bin/.
function(seanav_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${SEANAV_WARNINGS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
