# The library, as targets an engine can take apart (docs/design.md "Library targets"):
#   torqueskin_runtime (torqueskin::runtime)  load a fitted asset, evaluate it, pack it for the GPU:
#                                              Eigen and the glTF reader (tinygltf + Draco decoding) only
#   torqueskin_fit     (torqueskin::fit)      fit a model from examples: + Ceres, Draco's encoder
#   torqueskin_lint    (torqueskin::lint)     validate any glTF that carries the extension
#   torqueskin_tools   (torqueskin::tools)    what the CLI adds: the degree study, statistics, sample
#                                              generators, asset inspection
#   torqueskin         (torqueskin::torqueskin) all of them
# Layering (checked by tests/cli/check_layering.sh): model/ stands on nothing but util/; runtime/ and
# fit/ both stand on model/ and never include each other.
set(TSK_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The GPU layout header lives with the GLSL runtime (runtime_glsl/host/) and is public API here too
# (<torqueskin/gpu_blob.h> uses it): mirror it at its installed path for the build tree.
set(TSK_LAYOUT_HEADER ${PROJECT_SOURCE_DIR}/runtime_glsl/host/tsk_layout.h)
set(TSK_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(${TSK_LAYOUT_HEADER} ${TSK_GENERATED_INCLUDE}/torqueskin/runtime_glsl/tsk_layout.h COPYONLY)
# <torqueskin/version.h>: the project's one version number.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${TSK_GENERATED_INCLUDE}/torqueskin/version.h @ONLY)

set(TSK_RUNTIME_SOURCES
  model/blend_polynomial.cpp model/cholesky_factor.cpp model/model.cpp model/pose_features.cpp model/rotation.cpp model/linear_gradient.cpp
  model/vertex_skinning.cpp
  mesh/normals.cpp mesh/weld.cpp
  skeleton/mesh_geometry.cpp skeleton/morph_weights.cpp skeleton/pose.cpp skeleton/pose_file.cpp skeleton/skeleton.cpp
  io/accessor.cpp io/asset_document.cpp io/embed_images.cpp io/gltf_guard.cpp io/gltf_inputs.cpp io/gltf_load.cpp io/gltf_pair_output.cpp io/input_identity.cpp io/distinct_outputs.cpp io/finite_output.cpp io/output_file.cpp io/posed_mesh_writer.cpp
  io/temp_file_registry.cpp io/tinygltf_impl.cpp
  io/meshopt_asset.cpp io/meshopt_decode.cpp
  util/gltf_builder.cpp
  issues/codes.cpp issues/issue_sink.cpp issues/json_props.cpp
  extension/extension_reader.cpp extension/mesh_consistency.cpp extension/tsk_extension.cpp
  runtime/bench_poses.cpp runtime/evaluator.cpp runtime/fitted_asset.cpp runtime/gpu_blob.cpp runtime/normal_correction.cpp
  runtime/packed_solve.cpp runtime/predictor_basis.cpp runtime/rest_normals.cpp runtime/rest_offset_skinning.cpp runtime/runtime_noexcept.cpp runtime/skin_stream.cpp
  runtime/triangle_kernel.cpp
  animation/animation_pointer.cpp animation/clip_reader.cpp animation/gltf_keyframes.cpp animation/keyframe_interpolation.cpp
  animation/sample_clip.cpp)
set(TSK_FIT_SOURCES
  io/manifest.cpp io/draco_compress.cpp
  fit/alternating_fit.cpp fit/channel_fit.cpp fit/anchors.cpp fit/blend_polynomial.cpp fit/blend_weights.cpp fit/example_blend_weights.cpp fit/example_set.cpp fit/fit_model.cpp fit/moving_joints.cpp
  fit/poisson.cpp fit/polar.cpp fit/pose_space_baseline.cpp fit/predictor_pair.cpp fit/ridge_regression.cpp fit/rotational_regression.cpp
  fit/unskinned_shape.cpp fit/write_fitted_asset.cpp
  reattach/carry_over.cpp reattach/node_mapping.cpp reattach/position_match.cpp reattach/quantization.cpp reattach/reattach.cpp
  reattach/triangle_match.cpp)
set(TSK_LINT_SOURCES
  lint/accessor_data.cpp lint/animation_checks.cpp lint/core_skin_checks.cpp lint/draco_checks.cpp lint/extension_checks.cpp
  lint/glb_container.cpp lint/json_checks.cpp lint/lint.cpp lint/numeric_checks.cpp lint/report.cpp lint/resource_uris.cpp
  lint/smoke_evaluation.cpp
  facade/lint_facade.cpp)
set(TSK_TOOLS_SOURCES
  eval/angle_groups.cpp eval/blend_degrees.cpp eval/channel_degree_study.cpp eval/channel_study.cpp eval/degree_choice.cpp eval/degree_csv.cpp eval/degree_study.cpp
  eval/formulation_choice.cpp eval/heldout_rig.cpp eval/method_comparison.cpp eval/paired_comparison.cpp eval/study_folds.cpp
  stats/anova.cpp stats/f_distribution.cpp stats/paired_t_test.cpp stats/samples_csv.cpp stats/scheffe.cpp
  synth/dual_quaternion_skinning.cpp synth/limb_mesh.cpp synth/limb_samples.cpp synth/makehuman_sample.cpp
  synth/makehuman_body_sample.cpp synth/makehuman_gltf.cpp synth/makehuman_rig.cpp synth/channel_design.cpp
  synth/muscle_model.cpp synth/rig_samples.cpp synth/sample_files.cpp synth/twist_sample.cpp
  skeleton/asset_inspection.cpp
  dynamics/clip_torque.cpp dynamics/inverse_dynamics.cpp dynamics/mass_properties.cpp dynamics/motion_derivatives.cpp dynamics/surface_caps.cpp
  dynamics/torque_track_writer.cpp dynamics/welded_surface.cpp)

# One static library per part: public headers from include/, the private tree from src/, C++17 as
# a usage requirement, warnings for this project's own code only.
function(tsk_add_library name export_name)
  list(TRANSFORM ARGN PREPEND ${TSK_SRC}/)
  add_library(${name} STATIC ${ARGN})
  add_library(torqueskin::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${name} PUBLIC cxx_std_17)
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${TSK_GENERATED_INCLUDE}>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${TSK_SRC} ${TINYGLTF_INCLUDE_DIR})
  # tinygltf is compiled into the runtime archive under a namespace of ours (io/tinygltf_impl.cpp).
  target_compile_definitions(${name} PRIVATE ${TSK_TINYGLTF_DEFINITIONS})
  tsk_target_warnings(${name})
endfunction()

tsk_add_library(torqueskin_runtime runtime ${TSK_RUNTIME_SOURCES})
# Header-only dependencies are build-only: the archives' exported link interfaces keep just what links.
target_link_libraries(torqueskin_runtime
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> draco::draco_static)
target_link_libraries(torqueskin_runtime PRIVATE meshoptimizer::meshoptimizer)  # EXT_meshopt_compression input (io/meshopt_decode.cpp)

tsk_add_library(torqueskin_fit fit ${TSK_FIT_SOURCES})
target_link_libraries(torqueskin_fit PUBLIC torqueskin_runtime
  PRIVATE Ceres::ceres $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> draco::draco_static Threads::Threads)

tsk_add_library(torqueskin_lint lint ${TSK_LINT_SOURCES})
target_link_libraries(torqueskin_lint PUBLIC torqueskin_runtime
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> draco::draco_static)

tsk_add_library(torqueskin_tools tools ${TSK_TOOLS_SOURCES})
target_link_libraries(torqueskin_tools PUBLIC torqueskin_fit torqueskin_lint
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:PkgConfig::STB> Threads::Threads)

add_library(torqueskin INTERFACE)
add_library(torqueskin::torqueskin ALIAS torqueskin)
target_link_libraries(torqueskin INTERFACE torqueskin_runtime torqueskin_fit torqueskin_lint torqueskin_tools)

# Installed for integrators (find_package(torqueskin [COMPONENTS runtime fit lint tools]), see the
# top-level CMakeLists.txt): one export set per component, so a runtime-only consumer never needs the
# fitting stack's packages.
foreach(component runtime fit lint tools)
  install(TARGETS torqueskin_${component} EXPORT torqueskin-${component} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT torqueskin-${component} NAMESPACE torqueskin:: FILE torqueskin-${component}-targets.cmake DESTINATION ${TSK_INSTALL_CMAKEDIR})
endforeach()
install(TARGETS torqueskin EXPORT torqueskin-all)
install(EXPORT torqueskin-all NAMESPACE torqueskin:: FILE torqueskin-all-targets.cmake DESTINATION ${TSK_INSTALL_CMAKEDIR})
install(DIRECTORY include/torqueskin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${TSK_GENERATED_INCLUDE}/torqueskin/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/torqueskin)
install(FILES ${TSK_LAYOUT_HEADER} DESTINATION ${TSK_INSTALL_HOSTDIR})

# The CPU runtime's lane loops (triangle kernel, normals) vectorise only when sqrt need not set errno
# (nothing here reads errno).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/runtime/triangle_kernel.cpp src/runtime/normal_correction.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
endif()
