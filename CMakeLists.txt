cmake_minimum_required(VERSION 3.25)
project(torqueskin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(TSK_BUILD_TESTS "Build the test suite" ON)
option(TSK_BUILD_BENCH "Build the Google Benchmark suites" ON)

include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra)

add_subdirectory(libtorqueskin)
add_subdirectory(tools/torqueskin)
if(TSK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
