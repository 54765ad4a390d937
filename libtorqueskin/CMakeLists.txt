# The library: one file per algorithm (see README "Code map").
file(GLOB_RECURSE TSK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(torqueskin STATIC ${TSK_SOURCES})
# The GPU layout header lives with the GLSL runtime (runtime_glsl/host/) and is public API here too
# (<torqueskin/gpu_blob.h> uses it): mirror it at its installed path for the build tree.
set(TSK_LAYOUT_HEADER ${CMAKE_SOURCE_DIR}/runtime_glsl/host/tsk_layout.h)
configure_file(${TSK_LAYOUT_HEADER} ${CMAKE_BINARY_DIR}/generated/include/torqueskin/runtime_glsl/tsk_layout.h COPYONLY)
target_include_directories(torqueskin
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(torqueskin
  PUBLIC Eigen3::Eigen
  # Header-only ones are build-only: the archive's exported link interface keeps just what links.
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:PkgConfig::STB> draco::draco_static Threads::Threads)

# Installed for integrators (find_package(torqueskin), see the top-level CMakeLists.txt).
install(TARGETS torqueskin EXPORT torqueskinTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/torqueskin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${TSK_LAYOUT_HEADER} DESTINATION ${TSK_INSTALL_HOSTDIR})

# The CPU runtime's lane loops (triangle kernel, normals) vectorise only when sqrt need not set errno
# (nothing here reads errno).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/runtime/triangle_kernel.cpp src/runtime/normal_correction.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
endif()
