# The CLI uses the library through its public headers only (<torqueskin/...>): the private tree
# libtorqueskin/src is not on its include path, and tests/cli/check_public_includes.sh checks the sources.
add_executable(torqueskin_cli main.cpp formulation_option.cpp torque_option.cpp cmd_bench.cpp cmd_eval.cpp cmd_fit.cpp cmd_inspect.cpp cmd_lint.cpp cmd_pose.cpp frame_range.cpp cmd_reattach.cpp cmd_torque.cpp
  exit_status.cpp
  channel_eval.cpp cmd_stats.cpp cmd_synth.cpp eval_protocol.cpp eval_report.cpp eval_summary.cpp preview_launcher.cpp stats_report.cpp)
set_target_properties(torqueskin_cli PROPERTIES OUTPUT_NAME torqueskin RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(torqueskin_cli PRIVATE torqueskin CLI11::CLI11 nlohmann_json::nlohmann_json)
tsk_target_warnings(torqueskin_cli)
if(TARGET torqueskin_gpu)
  target_link_libraries(torqueskin_cli PRIVATE torqueskin_gpu)
endif()
# cmd_preview.cpp is torqueskin-preview's (it links Embree and OpenImageIO); the main CLI execs it.
if(TARGET torqueskin_render)
  add_executable(torqueskin_preview cmd_preview.cpp exit_status.cpp frame_range.cpp preview_frames.cpp preview_torque_panels.cpp torque_option.cpp)
  set_target_properties(torqueskin_preview PROPERTIES OUTPUT_NAME torqueskin-preview RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(torqueskin_preview PRIVATE torqueskin_render torqueskin CLI11::CLI11 nlohmann_json::nlohmann_json)
  tsk_target_warnings(torqueskin_preview)
  add_dependencies(torqueskin_cli torqueskin_preview)  # `torqueskin preview` and `eval --report` run it
endif()
install(TARGETS torqueskin_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
