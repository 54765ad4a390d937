# An engine's build that only evaluates: find_package(torqueskin COMPONENTS runtime) and nothing of
# the fitting stack. tests/cli/install_consumer.sh configures it with Ceres made unfindable
# (CMAKE_DISABLE_FIND_PACKAGE_Ceres), as on a machine without Ceres' development package.
cmake_minimum_required(VERSION 3.25)
project(torqueskin_runtime_consumer LANGUAGES CXX)

find_package(torqueskin 0.1 REQUIRED COMPONENTS runtime)
if(TARGET torqueskin::fit)
  message(FATAL_ERROR "COMPONENTS runtime also imported torqueskin::fit")
endif()

add_executable(runtime_consumer main.cpp)
target_link_libraries(runtime_consumer PRIVATE torqueskin::runtime)
# Built as an engine without exceptions: only <torqueskin/runtime_noexcept.h> reports errors.
target_compile_options(runtime_consumer PRIVATE -Wall -Wextra -Werror -fno-exceptions)
