file(GLOB TSK_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# cmd_preview.cpp is torqueskin-preview's (it links Embree and OpenImageIO); the main CLI execs it.
list(REMOVE_ITEM TSK_TOOL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_preview.cpp)
# The CLI uses the library through its public headers only (<torqueskin/...>; tests/cli/check_public_includes.sh).
add_executable(torqueskin_cli ${TSK_TOOL_SOURCES})
set_target_properties(torqueskin_cli PROPERTIES OUTPUT_NAME torqueskin RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(torqueskin_cli PRIVATE torqueskin CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET torqueskin_gpu)
  target_link_libraries(torqueskin_cli PRIVATE torqueskin_gpu)
endif()
if(TARGET torqueskin_render)
  add_executable(torqueskin_preview cmd_preview.cpp)
  set_target_properties(torqueskin_preview PROPERTIES OUTPUT_NAME torqueskin-preview RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(torqueskin_preview PRIVATE torqueskin_render torqueskin CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_dependencies(torqueskin_cli torqueskin_preview)  # `torqueskin preview` and `eval --report` run it
endif()
install(TARGETS torqueskin_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
