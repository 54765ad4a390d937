// The one translation unit that compiles tinygltf's implementation. Debian's libtinygltf.so is built
// without Draco, so we build it here with KHR_draco_mesh_compression decoding enabled, against the
// static Draco library (libdraco.so carries its own old tinygltf/stb copies; see docs/building.md).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_ENABLE_DRACO
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_NO_EXTERNAL_IMAGE  // images are never decoded: this tool keeps them as they are
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
