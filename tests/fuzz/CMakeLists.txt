# The lint fuzzer; cmake/Fuzzing.cmake adds this folder (with clang and the sanitizer flags) when
# TSK_BUILD_FUZZERS is ON.
add_executable(lint_fuzzer lint_fuzzer.cpp)
set_target_properties(lint_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_include_directories(lint_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/libtorqueskin/src)
target_link_libraries(lint_fuzzer PRIVATE torqueskin nlohmann_json::nlohmann_json)
target_compile_definitions(lint_fuzzer PRIVATE ${TSK_TINYGLTF_DEFINITIONS})
target_link_options(lint_fuzzer PRIVATE -fsanitize=fuzzer)

# A bounded run over seeds made from a small fitted arm and its broken variants:
#   cmake --build <dir> --target run_lint_fuzzer        (LINT_FUZZ_SECONDS, default 300)
set(LINT_FUZZ_SECONDS 300 CACHE STRING "Seconds the run_lint_fuzzer target fuzzes")
set(TSK_FUZZ_RUN bash ${CMAKE_CURRENT_SOURCE_DIR}/run_lint_fuzzer.sh $<TARGET_FILE:lint_fuzzer> $<TARGET_FILE:torqueskin_cli>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
add_custom_target(run_lint_fuzzer COMMAND ${TSK_FUZZ_RUN} ${LINT_FUZZ_SECONDS} DEPENDS lint_fuzzer torqueskin_cli USES_TERMINAL)
if(TSK_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level enables testing
  add_test(NAME lint_fuzzer_bounded COMMAND ${TSK_FUZZ_RUN} 30)  # a short run in the fuzz build's test suite
endif()

# The loader fuzzers, one per entry a command reads hostile files through: fit (manifest, rig,
# examples), pose (fitted model, pose file), inspect (any glTF). run_loader_fuzzers.sh prepares
# their sample and seeds:  cmake --build <dir> --target run_loader_fuzzers  (LOADER_FUZZ_SECONDS each)
foreach(fuzzer fit_fuzzer pose_fuzzer inspect_fuzzer)
  add_executable(${fuzzer} ${fuzzer}.cpp)
  set_target_properties(${fuzzer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_include_directories(${fuzzer} PRIVATE ${PROJECT_SOURCE_DIR}/libtorqueskin/src)
  target_link_libraries(${fuzzer} PRIVATE torqueskin)
  target_compile_definitions(${fuzzer} PRIVATE ${TSK_TINYGLTF_DEFINITIONS})
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
set(LOADER_FUZZ_SECONDS 120 CACHE STRING "Seconds each loader fuzzer runs in run_loader_fuzzers")
set(TSK_LOADER_FUZZ_RUN bash ${CMAKE_CURRENT_SOURCE_DIR}/run_loader_fuzzers.sh ${PROJECT_BINARY_DIR}/bin $<TARGET_FILE:torqueskin_cli>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/loader-work)
add_custom_target(run_loader_fuzzers COMMAND ${TSK_LOADER_FUZZ_RUN} ${LOADER_FUZZ_SECONDS}
  DEPENDS fit_fuzzer pose_fuzzer inspect_fuzzer torqueskin_cli USES_TERMINAL)
if(TSK_BUILD_TESTS)
  add_test(NAME loader_fuzzers_bounded COMMAND ${TSK_LOADER_FUZZ_RUN} 20)
endif()
