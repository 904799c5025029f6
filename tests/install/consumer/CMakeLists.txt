# A separate project that finds an installed seanav and links each of its targets (run by the
# install test, tests/install/check_install.cmake).
cmake_minimum_required(VERSION 3.21)
project(seanav_consumer LANGUAGES CXX)
find_package(seanav REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE seanav::core seanav::factors seanav::solvers seanav::sim
                                       seanav::eval)
