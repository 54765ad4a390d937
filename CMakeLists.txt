cmake_minimum_required(VERSION 3.25)
# The one version number: the package config, lint's validatorVersion and the CLI's --version read it.
project(torqueskin VERSION 0.1.0 LANGUAGES CXX)

# C++17 is a usage requirement of every target (target_compile_features), not a global setting, so
# the project also builds under add_subdirectory / FetchContent in a parent with other settings.
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(TSK_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for clang-tidy (tools/dev/lint.sh)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)  # tsk_target_warnings(target): per target and per compiler
include(cmake/Fuzzing.cmake)  # TSK_BUILD_FUZZERS (OFF): before the targets, whose flags it sets
include(GNUInstallDirs)
# Install destinations (the package config below points at the last two).
set(TSK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/torqueskin)
set(TSK_INSTALL_SHADERDIR ${CMAKE_INSTALL_DATADIR}/torqueskin/shaders)
set(TSK_INSTALL_HOSTDIR ${CMAKE_INSTALL_INCLUDEDIR}/torqueskin/runtime_glsl)

add_subdirectory(libtorqueskin)
include(cmake/Render.cmake)
if(TSK_BUILD_RENDER)
  add_subdirectory(libtorqueskin/render)
endif()
find_program(TSK_GLSLC_PROGRAM glslc)
if(TSK_GLSLC_PROGRAM)
  set(TSK_BUILD_GLSL_DEFAULT ON)
else()
  set(TSK_BUILD_GLSL_DEFAULT OFF)
endif()
option(TSK_BUILD_GLSL "Build the GLSL compute runtime (runtime_glsl/) and the CLI's vulkan/gl backends" ${TSK_BUILD_GLSL_DEFAULT})
if(TSK_BUILD_GLSL)
  add_subdirectory(runtime_glsl)
endif()
add_subdirectory(tools/torqueskin)

# The CMake package (find_package(torqueskin [COMPONENTS runtime fit lint tools])): the component
# targets torqueskin::runtime, ::fit, ::lint, ::tools, the umbrella torqueskin::torqueskin, and the
# shader directory.
# Each target's own install rules sit next to it; this only writes the config and version files.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/torqueskinConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/torqueskinConfig.cmake
  INSTALL_DESTINATION ${TSK_INSTALL_CMAKEDIR} PATH_VARS CMAKE_INSTALL_INCLUDEDIR TSK_INSTALL_SHADERDIR TSK_INSTALL_HOSTDIR)
# 0.x: a minor version may break the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/torqueskinConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/torqueskinConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/torqueskinConfigVersion.cmake
  DESTINATION ${TSK_INSTALL_CMAKEDIR})
if(TSK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
