// Reading glTF accessors into flat arrays, as glTF defines them: any component type, normalized
// integers mapped to [0,1] / [-1,1] (KHR_mesh_quantization), byteStride, sparse substitution, and
// accessors without a bufferView (zeros). Every read is bounds-checked against the buffer.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}

namespace tsk {

// count × components values as double. `what` names the accessor in error messages
// (e.g. "rig.glb: /meshes/0/primitives/0/attributes/POSITION").
std::vector<double> read_accessor_as_double(const tinygltf::Model& model, int accessor, const std::string& what);

// count × components values as unsigned integers (for indices and JOINTS_n); throws on float data.
std::vector<uint32_t> read_accessor_as_uint(const tinygltf::Model& model, int accessor, const std::string& what);

// One component at p (little-endian) of glTF component type `component_type` (5120…5126, and
// tinygltf's INT and DOUBLE), as double; normalized integers mapped to [0, 1] / [-1, 1]. 0 for an
// unknown type. Shared with lint, which reads accessors without tinygltf.
double read_component(const unsigned char* p, int component_type, bool normalized);

// Bytes per component of glTF component type `component_type` (5120…5126); 0 for any other, tinygltf's
// INT and DOUBLE included. The one such table: the reader, lint and the Draco writer share it.
size_t gltf_component_size(int component_type);

// The glTF name of component type `component_type` ("BYTE" … "FLOAT"); null for any other.
const char* gltf_component_name(int component_type);

// Number of components of the accessor's type.
int accessor_components(const tinygltf::Model& model, int accessor);

}  // namespace tsk
