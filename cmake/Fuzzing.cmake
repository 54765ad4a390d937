# The libFuzzer targets (tests/fuzz): configure a separate build folder with clang and
# -DTSK_BUILD_FUZZERS=ON (docs/lint-codes.md "Fuzzing"). Everything in that build is instrumented
# for coverage and checked by AddressSanitizer and UndefinedBehaviorSanitizer, so a finding inside
# the library stops the run with a stack trace.
option(TSK_BUILD_FUZZERS "Build the libFuzzer targets (needs clang; instruments the whole build)" OFF)
if(TSK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TSK_BUILD_FUZZERS needs clang (apt-get install clang libclang-rt-14-dev), then configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fuzz ${PROJECT_BINARY_DIR}/tests/fuzz)
endif()
