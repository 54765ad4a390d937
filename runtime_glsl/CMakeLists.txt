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

set(TSK_GLSL_PASSES features skin gradient rhs solve_forward solve_backward normals)
set(TSK_SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${TSK_SPV_DIR})
set(TSK_SPV_FILES)
set(TSK_GLSL_PASSES_SOURCES)
foreach(pass ${TSK_GLSL_PASSES})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${pass}.comp)
  list(APPEND TSK_GLSL_PASSES_SOURCES ${src})
  # Vulkan flavour (VULKAN defined by glslc) and the OpenGL flavour (checked here, compiled from
  # source by the GL driver at run time).
  add_custom_command(OUTPUT ${TSK_SPV_DIR}/${pass}.spv ${TSK_SPV_DIR}/${pass}.gl.spv
    COMMAND Vulkan::glslc --target-env=vulkan1.1 -O -Werror -o ${TSK_SPV_DIR}/${pass}.spv ${src}
    COMMAND Vulkan::glslc --target-env=opengl4.5 -O -Werror -o ${TSK_SPV_DIR}/${pass}.gl.spv ${src}
    DEPENDS ${src} COMMENT "glslc ${pass}.comp" VERBATIM)
  list(APPEND TSK_SPV_FILES ${TSK_SPV_DIR}/${pass}.spv ${TSK_SPV_DIR}/${pass}.gl.spv)
endforeach()
set(TSK_EMBED ${CMAKE_CURRENT_BINARY_DIR}/include/tsk_embedded_shaders.h)
add_custom_command(OUTPUT ${TSK_EMBED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${TSK_EMBED} "-DNAMES=${TSK_GLSL_PASSES}" -DSPV_DIR=${TSK_SPV_DIR}
          -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${TSK_SPV_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake VERBATIM)
add_custom_target(torqueskin_spirv DEPENDS ${TSK_SPV_FILES} ${TSK_EMBED})
# Installed for engines: the GLSL sources, their SPIR-V and the header-only host helpers. The
# torqueskin_gpu library is not: its API takes the library's private asset types (it is the CLI's
# and the tests' plumbing); engines build on host/ and the shaders instead.
install(FILES ${TSK_GLSL_PASSES_SOURCES} DESTINATION ${TSK_INSTALL_SHADERDIR})
install(FILES ${TSK_SPV_FILES} DESTINATION ${TSK_INSTALL_SHADERDIR}/spirv)
install(FILES host/tsk_vulkan.h host/tsk_gl.h DESTINATION ${TSK_INSTALL_HOSTDIR})  # tsk_layout.h: installed with the library

add_library(torqueskin_gpu STATIC gpu/gpu_evaluator.cpp gpu/vulkan_backend.cpp gpu/gl_backend.cpp gpu/egl_context.cpp ${TSK_EMBED})
add_dependencies(torqueskin_gpu torqueskin_spirv)
target_include_directories(torqueskin_gpu
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gpu ${CMAKE_CURRENT_SOURCE_DIR}/host
  PRIVATE ${CMAKE_SOURCE_DIR}/libtorqueskin/src ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(torqueskin_gpu PUBLIC torqueskin PRIVATE Vulkan::Vulkan OpenGL::OpenGL OpenGL::EGL)
target_compile_definitions(torqueskin_gpu PUBLIC TSK_HAVE_GPU=1)

# Benchmark (not a test): per-frame time of each backend next to the CPU reference.
add_executable(tsk_gpu_bench bench/gpu_bench.cpp)
set_target_properties(tsk_gpu_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(tsk_gpu_bench PRIVATE torqueskin_gpu)

if(TSK_BUILD_TESTS AND TSK_SPIRV_VAL)
  enable_testing()
  foreach(pass ${TSK_GLSL_PASSES})
    add_test(NAME spirv_val_${pass} COMMAND ${TSK_SPIRV_VAL} --target-env vulkan1.1 ${TSK_SPV_DIR}/${pass}.spv)
    add_test(NAME spirv_val_${pass}_gl COMMAND ${TSK_SPIRV_VAL} --target-env opengl4.5 ${TSK_SPV_DIR}/${pass}.gl.spv)
  endforeach()
endif()
