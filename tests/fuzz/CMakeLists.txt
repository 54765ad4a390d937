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
