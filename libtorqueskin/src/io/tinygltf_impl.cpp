// The one translation unit that compiles tinygltf's implementation. Debian's libtinygltf.so is built
// without Draco, so we build it here with KHR_draco_mesh_compression decoding enabled, against the
// static Draco library (libdraco.so carries its own old tinygltf/stb copies; see docs/building.md).
// Nothing of it is exported under its own names, so an engine that links its own tinygltf or stb
// alongside libtorqueskin_runtime.a gets no duplicate symbols: every target compiles with
// TSK_TINYGLTF_DEFINITIONS (cmake/Dependencies.cmake: tinygltf=tsk_tinygltf, and no stb at all,
// since the loaders install an image callback that keeps images undecoded, io/gltf_load.cpp, and
// nothing writes images through tinygltf).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_ENABLE_DRACO
#define TINYGLTF_NO_EXTERNAL_IMAGE  // images are never decoded: this tool keeps them as they are
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
