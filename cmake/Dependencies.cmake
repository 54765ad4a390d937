# Every dependency comes from Debian's packages (docs/building.md "Platform and packages").
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)            # also brings SuiteSparse::CHOLMOD
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)  # libmeshoptimizer-dev: EXT_meshopt_compression decoding
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# tinygltf: Debian's libtinygltf.so is built without Draco, so we compile its implementation
# ourselves (libtorqueskin/src/io/tinygltf_impl.cpp) and only need the header.
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
# ... under a namespace of ours, so an engine's own tinygltf cannot clash with it, and without stb
# (images are kept undecoded). Every target that compiles against the private tree (the libraries,
# the tests, the fuzzer) uses these definitions: tinygltf's inline code depends on them.
set(TSK_TINYGLTF_DEFINITIONS tinygltf=tsk_tinygltf TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)
if(TSK_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
