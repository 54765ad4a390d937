# The drop-in GLSL compute runtime: shaders compiled to SPIR-V at build time (validated with
# spirv-val), and libtorqueskin_gpu, the Vulkan (lavapipe or any driver) and OpenGL 4.5 (EGL,
# headless) device plumbing the CLI and the parity tests use. The core library stays GPU-free.
find_package(Vulkan COMPONENTS glslc)
find_program(TSK_SPIRV_VAL spirv-val)
find_package(OpenGL COMPONENTS OpenGL EGL)
if(NOT Vulkan_FOUND OR NOT Vulkan_glslc_FOUND OR NOT OpenGL_OpenGL_FOUND OR NOT OpenGL_EGL_FOUND)
  message(STATUS "torqueskin: GLSL runtime disabled (needs glslc, Vulkan, OpenGL and EGL)")
  return()
endif()

set(TSK_GLSL_PASSES features skin gradient rhs solve_forward solve_backward rest_offset normals)
set(TSK_SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
set(TSK_GLSL_DIR ${CMAKE_CURRENT_BINARY_DIR}/glsl)  # the generated prelude and the spliced sources
file(MAKE_DIRECTORY ${TSK_SPV_DIR} ${TSK_GLSL_DIR})
set(TSK_GLSL_SHADER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
set(TSK_GLSL_INCLUDES ${TSK_GLSL_SHADER_DIR}/solve.glsl)  # shared by solve_forward.comp and solve_backward.comp
set(TSK_GLSL_PASSES_SOURCES)
set(TSK_GLSL_SPLICED)
foreach(pass ${TSK_GLSL_PASSES})
  list(APPEND TSK_GLSL_PASSES_SOURCES ${TSK_GLSL_SHADER_DIR}/${pass}.comp)
  list(APPEND TSK_GLSL_SPLICED ${TSK_GLSL_DIR}/${pass}.comp)
endforeach()

# tsk_layout.h -> tsk_prelude.glsl (workgroup size, BINDING, the parameter block with every pass's named
# PassParams slots), and every pass with its #includes spliced in (what the GL path compiles at run
# time and what is installed). Fails the build when a shader's pc.<name>s and the host's slots disagree
# (ctest gpu_glsl_params runs the same check).
add_executable(tsk_glsl_prelude gen/glsl_prelude.cpp)
target_compile_features(tsk_glsl_prelude PRIVATE cxx_std_17)
tsk_target_warnings(tsk_glsl_prelude)
target_include_directories(tsk_glsl_prelude PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/host)
set(TSK_GLSL_PRELUDE ${TSK_GLSL_DIR}/tsk_prelude.glsl)
add_custom_command(OUTPUT ${TSK_GLSL_DIR}/prelude.stamp
  BYPRODUCTS ${TSK_GLSL_PRELUDE} ${TSK_GLSL_SPLICED}  # rewritten only when their text changes
  COMMAND tsk_glsl_prelude ${TSK_GLSL_DIR} ${TSK_GLSL_SHADER_DIR} ${TSK_GLSL_PASSES}
  COMMAND ${CMAKE_COMMAND} -E touch ${TSK_GLSL_DIR}/prelude.stamp
  DEPENDS tsk_glsl_prelude ${CMAKE_CURRENT_SOURCE_DIR}/host/tsk_layout.h ${TSK_GLSL_PASSES_SOURCES} ${TSK_GLSL_INCLUDES}
  COMMENT "tsk_glsl_prelude: tsk_prelude.glsl, spliced shaders" VERBATIM)

set(TSK_SPV_FILES)
foreach(pass ${TSK_GLSL_PASSES})
  # Vulkan flavour (VULKAN defined by glslc) from the source and its #includes; the OpenGL flavour from
  # the spliced text the GL driver compiles at run time (checked here).
  add_custom_command(OUTPUT ${TSK_SPV_DIR}/${pass}.spv ${TSK_SPV_DIR}/${pass}.gl.spv
    COMMAND Vulkan::glslc --target-env=vulkan1.1 -O -Werror -I ${TSK_GLSL_DIR} -o ${TSK_SPV_DIR}/${pass}.spv ${TSK_GLSL_SHADER_DIR}/${pass}.comp
    COMMAND Vulkan::glslc --target-env=opengl4.5 -O -Werror -o ${TSK_SPV_DIR}/${pass}.gl.spv ${TSK_GLSL_DIR}/${pass}.comp
    DEPENDS ${TSK_GLSL_SHADER_DIR}/${pass}.comp ${TSK_GLSL_INCLUDES} ${TSK_GLSL_DIR}/prelude.stamp ${TSK_GLSL_PRELUDE} ${TSK_GLSL_DIR}/${pass}.comp
    COMMENT "glslc ${pass}.comp" VERBATIM)
  list(APPEND TSK_SPV_FILES ${TSK_SPV_DIR}/${pass}.spv ${TSK_SPV_DIR}/${pass}.gl.spv)
endforeach()
set(TSK_EMBED ${CMAKE_CURRENT_BINARY_DIR}/include/tsk_embedded_shaders.h)
add_custom_command(OUTPUT ${TSK_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${TSK_EMBED} "-DNAMES=${TSK_GLSL_PASSES}" -DSPV_DIR=${TSK_SPV_DIR}
          -DSRC_DIR=${TSK_GLSL_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${TSK_SPV_FILES} ${TSK_GLSL_SPLICED} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake VERBATIM)
add_custom_target(torqueskin_spirv DEPENDS ${TSK_SPV_FILES} ${TSK_EMBED})
# Installed for engines: the GLSL sources, their SPIR-V and the header-only host helpers. The
# torqueskin_gpu library is not: its API takes the library's private asset types (it is the CLI's
# and the tests' plumbing); engines build on host/ and the shaders instead.
# The sources installed are the spliced ones: self-contained (no #include), as the GL path compiles them;
# the prelude goes with them for an engine's own passes.
install(FILES ${TSK_GLSL_SPLICED} ${TSK_GLSL_PRELUDE} DESTINATION ${TSK_INSTALL_SHADERDIR})
install(FILES ${TSK_SPV_FILES} DESTINATION ${TSK_INSTALL_SHADERDIR}/spirv)
install(FILES host/tsk_vulkan.h host/tsk_gl.h DESTINATION ${TSK_INSTALL_HOSTDIR})  # tsk_layout.h: installed with the library

add_library(torqueskin_gpu STATIC gpu/gpu_evaluator.cpp gpu/vulkan_backend.cpp gpu/gl_backend.cpp gpu/egl_context.cpp ${TSK_EMBED})
tsk_target_warnings(torqueskin_gpu)
add_dependencies(torqueskin_gpu torqueskin_spirv)
target_include_directories(torqueskin_gpu
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gpu ${CMAKE_CURRENT_SOURCE_DIR}/host
  PRIVATE ${PROJECT_SOURCE_DIR}/libtorqueskin/src ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(torqueskin_gpu PUBLIC torqueskin_runtime PRIVATE Vulkan::Vulkan OpenGL::OpenGL OpenGL::EGL)
# TSK_GLSL_SPLICED_DIR: the self-contained shader texts (what is installed), for tests that load them as an engine would.
target_compile_definitions(torqueskin_gpu PUBLIC TSK_HAVE_GPU=1 TSK_GLSL_SPLICED_DIR="${TSK_GLSL_DIR}")

# Benchmark (not a test): per-frame time of each backend next to the CPU reference.
add_executable(tsk_gpu_bench bench/gpu_bench.cpp)
tsk_target_warnings(tsk_gpu_bench)
set_target_properties(tsk_gpu_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(tsk_gpu_bench PRIVATE torqueskin_gpu)

if(TSK_BUILD_TESTS AND TSK_SPIRV_VAL)
  enable_testing()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/glsl_check)
  add_test(NAME gpu_glsl_params COMMAND tsk_glsl_prelude ${CMAKE_CURRENT_BINARY_DIR}/glsl_check ${TSK_GLSL_SHADER_DIR} ${TSK_GLSL_PASSES})
  foreach(pass ${TSK_GLSL_PASSES})
    add_test(NAME spirv_val_${pass} COMMAND ${TSK_SPIRV_VAL} --target-env vulkan1.1 ${TSK_SPV_DIR}/${pass}.spv)
    add_test(NAME spirv_val_${pass}_gl COMMAND ${TSK_SPIRV_VAL} --target-env opengl4.5 ${TSK_SPV_DIR}/${pass}.gl.spv)
  endforeach()
endif()
