#include "reattach/quantization.h"

#include <tiny_gltf.h>

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>

#include <algorithm>
#include <cmath>

#include "io/accessor.h"

namespace tsk {

namespace {

// One step of an integer component type in accessor units: 1, or 1/max for normalized ones.
double integer_step(int component_type, bool normalized) {
  if (!normalized) return 1.0;
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return 1.0 / 127.0;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1.0 / 255.0;
    case TINYGLTF_COMPONENT_TYPE_SHORT: return 1.0 / 32767.0;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 1.0 / 65535.0;
    default: return 1.0 / 4294967295.0;
  }
}

// The grid the integers actually sit on, in units of the type: an encoder may quantize to fewer bits
// than its storage type holds (glTF-Transform's 14-bit positions in SHORT) and round again to store.
// Per axis the smallest gap between distinct values; the coarsest axis counts; a gap above one unit
// (double rounding) gets one unit more for the second rounding.
double grid_units(const std::vector<double>& xyz, double type_step) {
  double coarsest = 1.0;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (size_t i = c; i < xyz.size(); i += 3) v.push_back(std::round(xyz[i] / type_step));
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    double gap = 0.0;
    for (size_t i = 1; i < v.size(); ++i) gap = gap == 0.0 ? v[i] - v[i - 1] : std::min(gap, v[i] - v[i - 1]);
    if (gap > 1.0) coarsest = std::max(coarsest, gap + 1.0);
  }
  return coarsest;
}

// Draco's POSITION quantization step, decoded from the primitive's bitstream with the transform
// skipped (so the attribute keeps its quantization parameters); 0 when unquantized or unreadable.
double draco_position_step(const tinygltf::Model& model, const tinygltf::Value& ext) {
  const tinygltf::Value& bv = ext.Get("bufferView");
  const tinygltf::Value& attrs = ext.Get("attributes");
  if (!bv.IsInt() || !attrs.IsObject() || !attrs.Has("POSITION") || !attrs.Get("POSITION").IsInt()) return 0.0;
  const int view = bv.Get<int>();
  if (view < 0 || view >= static_cast<int>(model.bufferViews.size())) return 0.0;
  const auto& v = model.bufferViews[view];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size())) return 0.0;
  const auto& data = model.buffers[v.buffer].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) return 0.0;
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data.data() + v.byteOffset), v.byteLength);
  draco::Decoder decoder;
  decoder.SetSkipAttributeTransform(draco::GeometryAttribute::POSITION);
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return 0.0;
  const draco::PointAttribute* att = decoded.value()->GetAttributeByUniqueId(static_cast<uint32_t>(attrs.Get("POSITION").Get<int>()));
  if (!att) return 0.0;
  draco::AttributeQuantizationTransform q;
  if (!q.InitFromAttribute(*att) || q.quantization_bits() <= 0 || q.quantization_bits() > 30) return 0.0;
  return static_cast<double>(q.range()) / static_cast<double>((1u << q.quantization_bits()) - 1u);
}

}  // namespace

PositionQuantization detect_position_quantization(const tinygltf::Model& model, int mesh, const std::string& file) {
  PositionQuantization q;
  if (mesh < 0 || mesh >= static_cast<int>(model.meshes.size()))
    throw Error(file + ": /meshes/" + std::to_string(mesh) + ": does not exist");
  const auto& prims = model.meshes[mesh].primitives;
  for (size_t p = 0; p < prims.size(); ++p) {
    const auto it = prims[p].attributes.find("POSITION");
    if (it == prims[p].attributes.end() || it->second < 0 || it->second >= static_cast<int>(model.accessors.size())) continue;
    const auto& acc = model.accessors[it->second];
    const char* name = gltf_component_name(acc.componentType);
    const std::string type = name ? name : "unknown";
    if (p == 0) {
      q.component_type = type;
      q.normalized = acc.normalized;
    } else if (q.component_type != type || q.normalized != acc.normalized) {
      q.component_type = "mixed";
    }
    double step = 0.0;
    if (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) {
      q.quantized = true;
      step = integer_step(acc.componentType, acc.normalized) *
             grid_units(read_accessor_as_double(model, it->second, file + ": /accessors/" + std::to_string(it->second)),
                        integer_step(acc.componentType, acc.normalized));
    }
    const auto draco = prims[p].extensions.find("KHR_draco_mesh_compression");
    if (draco != prims[p].extensions.end()) {
      const double d = draco_position_step(model, draco->second);
      if (d > 0.0) {
        q.quantized = true;
        q.component_type += " (Draco)";
        step = std::max(step, d);
      }
    }
    q.step = std::max(q.step, step);
  }
  return q;
}

void derive_match_tolerance(PositionQuantization& q, const tinygltf::Model& model, const MeshGeometry& g, const std::vector<Mat4>& joints) {
  // Rounding of POSITION through the largest joint matrix.
  double column_sum = 0.0, column_max = 0.0;
  for (const Mat4& m : joints) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double c = m.block<3, 1>(0, k).norm();
      sum += c;
      column_max = std::max(column_max, c);
    }
    column_sum = std::max(column_sum, sum);
  }
  if (joints.empty()) column_sum = 3.0, column_max = 1.0;
  q.world_step = q.step * column_max;
  double tolerance = 0.5 * q.step * column_sum;
  // Quantized WEIGHTS move a vertex at the rest pose where its joints' matrices differ there.
  double weight_step = 0.0;
  const auto& prims = model.meshes[g.mesh].primitives;
  for (const auto& prim : prims)
    for (const auto& [key, acc] : prim.attributes)
      if (key.rfind("WEIGHTS_", 0) == 0 && acc >= 0 && acc < static_cast<int>(model.accessors.size()) &&
          model.accessors[acc].componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        weight_step = std::max(weight_step, integer_step(model.accessors[acc].componentType, true));
  if (weight_step > 0.0 && !g.influence_offset.empty()) {
    double spread = 0.0;
    for (size_t v = 0; v < g.vertex_count(); ++v) {
      const uint32_t a = g.influence_offset[v], b = g.influence_offset[v + 1];
      for (uint32_t i = a; i < b; ++i)
        for (uint32_t j = i + 1; j < b; ++j) {
          const Mat4& mi = joints[g.influence_joint[i]];
          const Mat4& mj = joints[g.influence_joint[j]];
          const Vec3 pi = mi.block<3, 3>(0, 0) * g.positions[v] + mi.block<3, 1>(0, 3);
          const Vec3 pj = mj.block<3, 3>(0, 0) * g.positions[v] + mj.block<3, 1>(0, 3);
          spread = std::max(spread, static_cast<double>(b - a) * (pi - pj).norm());
        }
    }
    tolerance += weight_step * spread;
  }
  q.tolerance = tolerance + 1e-5 * q.model_diagonal;
}

}  // namespace tsk
