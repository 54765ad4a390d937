# One executable per unit-test file, so each module's tests build and fail on their own.
include(GoogleTest)
set(TSK_UNIT_TESTS
  alternating_fit_test anchors_test animation_test blend_polynomial_test blend_weights_test deformation_gradient_test eval_test
  evaluator_alloc_test gpu_channels_test gpu_parity_test gpu_render_test lbs_baseline_test lint_test load_guard_test manifest_errors_test meshopt_input_test
  morph_weights_test pipeline_test
  output_safety_test poisson_test polar_test preview_channels_test public_api_test real_assets_test rest_formulation_test rest_linear_test ridge_regression_test several_channels_test
  reattach_test
  rotational_regression_test
  channel_design_test channel_eval_test
  dynamics_test
  runtime_kernels_test stats_test synth_test)
foreach(test_name ${TSK_UNIT_TESTS})
  add_executable(${test_name} unit/${test_name}.cpp)
  target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/libtorqueskin/src ${TINYGLTF_INCLUDE_DIR})
  target_link_libraries(${test_name} PRIVATE torqueskin GTest::gtest_main nlohmann_json::nlohmann_json Ceres::ceres)
  target_compile_definitions(${test_name} PRIVATE ${TSK_TINYGLTF_DEFINITIONS})
  tsk_target_warnings(${test_name})
  target_compile_definitions(${test_name} PRIVATE
    TSK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TSK_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    TSK_CLI="$<TARGET_FILE:torqueskin_cli>")
  if(test_name STREQUAL "real_assets_test")
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS shared-data)
  else()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
# The meshopt tests encode their inputs with the library the loader decodes with.
target_link_libraries(meshopt_input_test PRIVATE meshoptimizer::meshoptimizer)
# The GPU parity test needs the GLSL runtime's library; without it, it builds as a skip.
if(TARGET gpu_parity_test AND TARGET torqueskin_gpu)
  target_link_libraries(gpu_parity_test PRIVATE torqueskin_gpu)
  target_compile_definitions(gpu_parity_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/gpu_parity")
endif()
# Several torque channels on the GLSL runtime: the same scratch dir, so the rest-linear arm is fitted once.
if(TARGET gpu_channels_test AND TARGET torqueskin_gpu)
  target_link_libraries(gpu_channels_test PRIVATE torqueskin_gpu)
  target_compile_definitions(gpu_channels_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/gpu_parity")
endif()
target_compile_definitions(several_channels_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/several_channels")
target_compile_definitions(preview_channels_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/preview_channels")
# The render test draws the runtime's output buffer with GL 4.5 itself (EGL, libOpenGL by name: the
# OpenGL:: targets live in runtime_glsl's scope) and writes PNGs with stb (compiled into the test itself).
if(TARGET gpu_render_test AND TARGET torqueskin_gpu)
  target_link_libraries(gpu_render_test PRIVATE torqueskin_gpu OpenGL EGL PkgConfig::STB)
  target_compile_definitions(gpu_render_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/gpu_render")
endif()
# CLI and cross-tool tests: cli/<name>.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR.
set(TSK_CLI_TESTS
  check_layering check_public_includes eval_channels eval_cli eval_paired_vs_scipy exit_codes fit_draco fit_pose_cli gltf_transform_pipeline gpu_pose hostile_inputs input_registration
  install_consumer lint_corpus lint_samples makehuman_sample output_safety pose_animation preview_animation preview_golden real_assets reattach schema_and_validator
  silent_wrong stats_vs_statsmodels
  makehuman_body_sample
  synth_reproducible torque_command twist_sample uri_confinement
  meshopt_input threejs_load animation_roundtrip)
foreach(test_name ${TSK_CLI_TESTS})
  add_test(NAME cli_${test_name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${test_name}.sh $<TARGET_FILE:torqueskin_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${test_name})
endforeach()
# The tests that read ../shared/data (the real third-party assets and the MakeHuman body): label
# shared-data; each says it skipped when the folder is missing (exit 77), and fails instead when
# TSK_REQUIRE_SHARED_DATA=1 (.ci/run sets it).
set_tests_properties(cli_real_assets cli_makehuman_sample cli_fit_draco PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77)
# Blender add-on (tools/blender): label blender; skipped (77) without a `blender` command, a failure instead when
# TSK_REQUIRE_BLENDER=1 (tools/dev/test.sh installs Blender and sets it) or TSK_REQUIRE_SHARED_DATA=1 (.ci/run).
add_test(NAME cli_blender_roundtrip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/blender_roundtrip.sh $<TARGET_FILE:torqueskin_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_blender_roundtrip)
set_tests_properties(cli_blender_roundtrip PROPERTIES LABELS blender SKIP_RETURN_CODE 77 TIMEOUT 900)
set_tests_properties(cli_makehuman_body_sample PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77)
