#include "io/posed_mesh_writer.h"

#include <torqueskin/types.h>

#include <cmath>

#include "io/asset_document.h"
#include "util/gltf_builder.h"

namespace tsk {

void write_posed_mesh(const std::string& path, const MeshGeometry& g, const std::string& node_name, const std::vector<float>& positions,
                      const std::vector<float>& normals) {
  // A NaN would make invalid glTF (null min/max); refuse before writing, naming the first vertex.
  for (const auto* values : {&positions, &normals})
    for (size_t i = 0; i < values->size(); ++i)
      if (!std::isfinite((*values)[i]))
        throw Error(path + ": not written: the posed mesh's vertex " + std::to_string(i / 3) + " has a " +
                    (values == &positions ? "position" : "normal") +
                    " that is not a finite number; the model or the pose gives NaN or infinity there (check them with `torqueskin lint`)");
  ojson doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "torqueskin pose"}};
  doc["scene"] = 0;
  doc["scenes"] = ojson::array({ojson{{"nodes", ojson::array({0})}}});
  std::vector<uint8_t> bin;
  GltfBuilder b(doc, bin, 0);
  ojson prims = ojson::array();
  const size_t np = g.primitive_offset.size() - 1;
  size_t tri = 0;
  for (size_t p = 0; p < np; ++p) {
    const uint32_t v0 = g.primitive_offset[p], v1 = g.primitive_offset[p + 1];
    std::vector<float> pos(positions.begin() + 3 * v0, positions.begin() + 3 * v1);
    std::vector<float> nrm(normals.begin() + 3 * v0, normals.begin() + 3 * v1);
    std::vector<uint32_t> idx;
    while (tri < g.triangles.size() && g.triangles[tri][0] < v1) {
      for (uint32_t v : g.triangles[tri]) idx.push_back(v - v0);
      ++tri;
    }
    ojson prim;
    prim["attributes"] = {{"POSITION", b.add_floats(pos, "VEC3", 34962, true)}, {"NORMAL", b.add_floats(nrm, "VEC3", 34962)}};
    prim["indices"] = b.add_uint32(idx, "SCALAR", 34963);
    prim["mode"] = 4;
    prims.push_back(prim);
  }
  b.finish();
  doc["meshes"] = ojson::array({ojson{{"primitives", prims}}});
  doc["nodes"] = ojson::array({ojson{{"name", node_name}, {"mesh", 0}}});
  AssetDocument out;
  out.json = std::move(doc);
  out.bin = std::move(bin);
  save_asset_document(std::move(out), path);
}

}  // namespace tsk
