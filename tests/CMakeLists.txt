# One executable per unit-test file, so each module's tests build and fail on their own.
include(GoogleTest)
file(GLOB TSK_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
foreach(test_src ${TSK_UNIT_TESTS})
  get_filename_component(test_name ${test_src} NAME_WE)
  add_executable(${test_name} ${test_src})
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
# The GPU parity test needs the GLSL runtime's library; without it, it builds as a skip.
if(TARGET gpu_parity_test AND TARGET torqueskin_gpu)
  target_link_libraries(gpu_parity_test PRIVATE torqueskin_gpu)
  target_compile_definitions(gpu_parity_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/gpu_parity")
endif()
# The render test draws the runtime's output buffer with GL 4.5 itself (EGL, libOpenGL by name: the
# OpenGL:: targets live in runtime_glsl's scope) and writes PNGs with stb (implemented in libtorqueskin).
if(TARGET gpu_render_test AND TARGET torqueskin_gpu)
  target_link_libraries(gpu_render_test PRIVATE torqueskin_gpu OpenGL EGL PkgConfig::STB)
  target_compile_definitions(gpu_render_test PRIVATE TSK_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/gpu_render")
endif()
file(GLOB TSK_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(test_sh ${TSK_CLI_TESTS})
  get_filename_component(test_name ${test_sh} NAME_WE)
  add_test(NAME cli_${test_name} COMMAND bash ${test_sh} $<TARGET_FILE:torqueskin_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${test_name})
endforeach()
# The tests that read ../shared/data (the real third-party assets and the MakeHuman body): label
# shared-data; each says it skipped when the folder is missing (exit 77), and fails instead when
# TSK_REQUIRE_SHARED_DATA=1 (.ci/run sets it).
set_tests_properties(cli_real_assets cli_makehuman_sample cli_fit_draco PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77)
