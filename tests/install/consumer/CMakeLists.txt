# A separate project that finds an installed seanav and links seanav::solvers (run by the
# install test in tests/install/CMakeLists.txt).
cmake_minimum_required(VERSION 3.21)
project(seanav_consumer LANGUAGES CXX)
find_package(seanav REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE seanav::solvers)
