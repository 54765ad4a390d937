#include "lint/draco_checks.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

namespace tsk::lint {

DracoFacts check_draco_primitive(const json& prim, const std::string& pointer, const std::map<std::string, int64_t>& attributes,
                                 const GltfData& data, IssueSink& report) {
  DracoFacts out;
  Props props(report);
  const std::string ptr = pointer_join(pointer_join(pointer, "extensions"), "KHR_draco_mesh_compression");
  const json& ext = prim["extensions"]["KHR_draco_mesh_compression"];
  if (!ext.is_object()) {
    props.mismatch(ext, ptr, "object");
    return out;
  }
  int64_t view = -1;
  const json* attrs = props.object(ext, ptr, "attributes", true);
  if (!props.index(ext, ptr, "bufferView", true, data.view_count(), view) || !attrs) return out;
  const std::string_view bytes = data.view_data(view);
  if (bytes.empty()) {
    report.add("TSK_DRACO_INVALID", pointer_join(ptr, "bufferView"),
               "bufferView " + std::to_string(view) + " is not readable (see /bufferViews/" + std::to_string(view) + ").");
    return out;
  }
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    report.add("TSK_DRACO_INVALID", pointer_join(ptr, "bufferView"),
               "The Draco bitstream does not decode: " + decoded.status().error_msg_string() + ".");
    return out;
  }
  const std::unique_ptr<draco::Mesh>& mesh = decoded.value();
  out.points = mesh->num_points();
  out.faces = mesh->num_faces();
  bool ok = out.faces > 0;
  if (!ok) report.add("TSK_DRACO_INVALID", ptr, "The Draco mesh has no faces.");
  for (auto it = attrs->begin(); it != attrs->end(); ++it) {
    const std::string p = pointer_join(pointer_join(ptr, "attributes"), it.key());
    int64_t id;
    if (!props.as_integer(it.value(), p, id)) {
      ok = false;
      continue;
    }
    if (!attributes.count(it.key())) {
      report.add("TSK_DRACO_INVALID", p, "The primitive has no attribute " + it.key() + " for this Draco attribute.");
      ok = false;
      continue;
    }
    const draco::PointAttribute* a = id >= 0 && id <= UINT32_MAX ? mesh->GetAttributeByUniqueId(static_cast<uint32_t>(id)) : nullptr;
    if (!a) {
      report.add("TSK_DRACO_INVALID", p, "The Draco bitstream has no attribute with id " + std::to_string(id) + ".");
      ok = false;
    } else if (a->num_components() < 1 || a->num_components() > 4) {
      report.add("TSK_DRACO_INVALID", p,
                 "Draco attribute " + std::to_string(id) + " has " + std::to_string(a->num_components()) +
                     " components; glTF vertex attributes have 1 to 4.");
      ok = false;
    }
  }
  out.ok = ok;
  return out;
}

}  // namespace tsk::lint
