# The library: one file per algorithm (see README "Code map").
file(GLOB_RECURSE TSK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(torqueskin STATIC ${TSK_SOURCES})
target_include_directories(torqueskin
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(torqueskin
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json PkgConfig::STB draco::draco_static Threads::Threads)
