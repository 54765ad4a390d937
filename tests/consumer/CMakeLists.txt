# An integrator's build against an installed torqueskin (tests/cli/install_consumer.sh drives it):
# find_package, link the exported target, compile every installed public header on its own.
cmake_minimum_required(VERSION 3.25)
project(torqueskin_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(torqueskin 0.1 REQUIRED OPTIONAL_COMPONENTS GLSL)

# Self-contained public headers: each one alone in its own translation unit.
file(GLOB headers ${torqueskin_INCLUDE_DIR}/torqueskin/*.h)
if(torqueskin_GLSL_FOUND)
  list(APPEND headers ${torqueskin_HOST_INCLUDE_DIR}/tsk_layout.h)
endif()
if(NOT headers)
  message(FATAL_ERROR "no public headers under ${torqueskin_INCLUDE_DIR}/torqueskin")
endif()
set(header_tus)
foreach(h ${headers})
  get_filename_component(name ${h} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_${name}.cpp)
  file(WRITE ${tu} "#include \"${h}\"\n")
  list(APPEND header_tus ${tu})
endforeach()
add_library(consumer_headers OBJECT ${header_tus})
target_link_libraries(consumer_headers PRIVATE torqueskin::torqueskin)
target_compile_options(consumer_headers PRIVATE -Wall -Wextra -Werror)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE torqueskin::torqueskin)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
if(torqueskin_GLSL_FOUND)  # installed only where the GLSL runtime was built
  target_compile_definitions(consumer PRIVATE TSK_SHADER_DIR="${torqueskin_SHADER_DIR}")
endif()
