#include "io/draco_compress.h"

#include <torqueskin/types.h>

#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <set>

#include "io/accessor.h"

namespace tsk {

namespace {

constexpr const char* kDraco = "KHR_draco_mesh_compression";

struct Attribute {
  std::string name;
  int accessor = -1;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
  size_t element = 0;          // bytes per vertex, tightly packed
  std::vector<uint8_t> bytes;  // count × element, with sparse substitution applied
  int unique_id = -1;          // in the Draco bitstream
};

struct Pending {
  int primitive = -1;
  std::vector<Attribute> attributes;
  int indices = -1;  // accessor; -1: the primitive had none and gets one
  size_t count = 0;
  draco::EncoderBuffer encoded;
  std::vector<double> pos_min, pos_max;  // decoded bounds, when POSITION is quantized
};

draco::DataType draco_type(int ct) {
  switch (ct) {
    case 5120: return draco::DT_INT8;
    case 5121: return draco::DT_UINT8;
    case 5122: return draco::DT_INT16;
    case 5123: return draco::DT_UINT16;
    case 5125: return draco::DT_UINT32;
    default: return draco::DT_FLOAT32;
  }
}

draco::GeometryAttribute::Type draco_semantic(const std::string& name) {
  if (name == "POSITION") return draco::GeometryAttribute::POSITION;
  if (name == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (name.rfind("TEXCOORD_", 0) == 0) return draco::GeometryAttribute::TEX_COORD;
  if (name.rfind("COLOR_", 0) == 0) return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;  // JOINTS_n, WEIGHTS_n, TANGENT, _CUSTOM
}

// o[key], or an empty array when absent (value() would copy, and a reference to its copy dangles).
const ojson& member(const ojson& o, const char* key) {
  static const ojson empty = ojson::array();
  return o.is_object() && o.contains(key) ? o[key] : empty;
}

// o[key] as a non-negative integer; `where` is "file: pointer" of `o`.
size_t size_at(const ojson& o, const char* key, size_t fallback, const std::string& where) {
  if (!o.contains(key)) return fallback;
  if (!o[key].is_number_unsigned()) throw Error(where + "/" + key + ": must be a non-negative integer");
  return o[key].get<size_t>();
}

class Context {
 public:
  Context(const AssetDocument& doc, const std::string& file) : doc_(doc), file_(file) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const { throw Error(file_ + ": " + pointer + ": " + what); }

  const ojson& accessor(int i, const std::string& pointer) const {
    const ojson& accs = member(doc_.json, "accessors");
    if (i < 0 || static_cast<size_t>(i) >= accs.size()) fail(pointer, "names accessor " + std::to_string(i) + ", which does not exist");
    return accs[i];
  }

  size_t size(const ojson& o, const char* key, size_t fallback, const std::string& pointer) const {
    return size_at(o, key, fallback, file_ + ": " + pointer);
  }

  // `count` elements of `element` bytes starting at accessor/sparse offset `extra` of bufferView
  // `view`, `stride` apart (0: the view's byteStride, else tightly packed).
  void copy_view(size_t view, size_t extra, size_t stride, size_t count, size_t element, uint8_t* out, const std::string& pointer) const {
    const ojson& views = member(doc_.json, "bufferViews");
    if (view >= views.size()) fail(pointer, "names bufferView " + std::to_string(view) + ", which does not exist");
    const ojson& v = views[view];
    const std::string vp = "/bufferViews/" + std::to_string(view);
    const size_t offset = size(v, "byteOffset", 0, vp), length = size(v, "byteLength", 0, vp);
    if (stride == 0) stride = size(v, "byteStride", 0, vp);
    if (stride == 0) stride = element;
    if (count == 0) return;
    if (extra + stride * (count - 1) + element > length || offset + length > doc_.bin.size())
      fail(pointer, "its data runs past the end of bufferView " + std::to_string(view) + " or of the buffer");
    for (size_t i = 0; i < count; ++i) std::memcpy(out + i * element, doc_.bin.data() + offset + extra + i * stride, element);
  }

  Attribute read(const std::string& name, int index, const std::string& pointer) const {
    const ojson& acc = accessor(index, pointer);
    Attribute a;
    a.name = name;
    a.accessor = index;
    a.component_type = acc.value("componentType", 0);
    const std::string type = acc.value("type", std::string());
    a.components = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 0;
    if (a.components == 0)
      fail(pointer, "accessor " + std::to_string(index) + " has type \"" + type +
                        "\"; Draco attributes must be SCALAR or VEC2..VEC4 (fit without --draco)");
    if (gltf_component_size(a.component_type) == 0) fail(pointer, "accessor " + std::to_string(index) + " has an unknown componentType");
    a.normalized = acc.value("normalized", false);
    a.element = gltf_component_size(a.component_type) * a.components;
    const std::string where = "/accessors/" + std::to_string(index);
    const size_t count = size(acc, "count", 0, where);
    a.bytes.assign(count * a.element, 0);  // no bufferView: zeros, as glTF defines
    if (acc.contains("bufferView"))
      copy_view(size(acc, "bufferView", 0, where), size(acc, "byteOffset", 0, where), 0, count, a.element, a.bytes.data(), where);
    if (acc.contains("sparse")) {
      const ojson& s = acc["sparse"];
      const size_t n = size(s, "count", 0, where + "/sparse");
      const ojson& si = s.value("indices", ojson::object());
      const ojson& sv = s.value("values", ojson::object());
      const int ict = si.value("componentType", 0);
      const size_t isz = gltf_component_size(ict);
      if (isz == 0 || ict == 5126 || !si.contains("bufferView") || !sv.contains("bufferView")) fail(where + "/sparse", "is malformed");
      std::vector<uint8_t> idx(n * isz), val(n * a.element);
      copy_view(size(si, "bufferView", 0, where + "/sparse/indices"), size(si, "byteOffset", 0, where + "/sparse/indices"), isz, n, isz,
                idx.data(), where + "/sparse/indices");
      copy_view(size(sv, "bufferView", 0, where + "/sparse/values"), size(sv, "byteOffset", 0, where + "/sparse/values"), a.element, n,
                a.element, val.data(), where + "/sparse/values");
      for (size_t k = 0; k < n; ++k) {
        uint32_t i = 0;
        if (isz == 1) i = idx[k];
        if (isz == 2) {
          uint16_t t;
          std::memcpy(&t, &idx[2 * k], 2);
          i = t;
        }
        if (isz == 4) std::memcpy(&i, &idx[4 * k], 4);
        if (i >= count) fail(where + "/sparse/indices", "index " + std::to_string(i) + " is not below count " + std::to_string(count));
        std::memcpy(a.bytes.data() + i * a.element, val.data() + k * a.element, a.element);
      }
    }
    return a;
  }

 private:
  const AssetDocument& doc_;
  const std::string& file_;
};

// How many times each accessor is referenced by the parts of glTF that name accessors.
std::map<int, int> accessor_uses(const ojson& j) {
  std::map<int, int> uses;
  auto add = [&](const ojson& v) {
    if (v.is_number_integer()) ++uses[v.get<int>()];
  };
  auto add_values = [&](const ojson& o) {
    if (o.is_object())
      for (const auto& [k, v] : o.items()) add(v);
  };
  for (const auto& m : member(j, "meshes"))
    for (const auto& p : member(m, "primitives")) {
      add_values(p.value("attributes", ojson::object()));
      if (p.contains("indices")) add(p["indices"]);
      for (const auto& t : member(p, "targets")) add_values(t);
    }
  for (const auto& s : member(j, "skins"))
    if (s.contains("inverseBindMatrices")) add(s["inverseBindMatrices"]);
  for (const auto& a : member(j, "animations"))
    for (const auto& s : member(a, "samplers")) {
      if (s.contains("input")) add(s["input"]);
      if (s.contains("output")) add(s["output"]);
    }
  for (const auto& n : member(j, "nodes"))
    if (n.contains("extensions") && n["extensions"].contains("EXT_mesh_gpu_instancing"))
      add_values(n["extensions"]["EXT_mesh_gpu_instancing"].value("attributes", ojson::object()));
  return uses;
}

// Every "bufferView" index anywhere in the JSON (accessors, sparse, images, extensions); `remap`
// non-null rewrites them.
void visit_buffer_views(ojson& j, std::set<size_t>* seen, const std::vector<long>* remap) {
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) {
      if (k == "bufferView" && v.is_number_unsigned()) {
        if (seen) seen->insert(v.get<size_t>());
        if (remap && v.get<size_t>() < remap->size()) v = (*remap)[v.get<size_t>()];
      } else {
        visit_buffer_views(v, seen, remap);
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) visit_buffer_views(v, seen, remap);
  }
}

void encode_and_verify(Pending& p, const std::vector<uint32_t>& indices, const DracoOptions& options, const Context& ctx,
                       const std::string& pointer) {
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<uint32_t>(p.count));
  int position = -1, position_id = -1;  // index in p.attributes, Draco attribute id
  for (auto& a : p.attributes) {
    // Identity point → value mapping, one value per glTF vertex: nothing is merged or reordered.
    auto pa = std::make_unique<draco::PointAttribute>();
    pa->Init(draco_semantic(a.name), static_cast<int8_t>(a.components), draco_type(a.component_type), a.normalized, p.count);
    for (size_t i = 0; i < p.count; ++i)
      pa->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), a.bytes.data() + i * a.element);
    const int id = mesh.AddAttribute(std::move(pa));
    if (id < 0) ctx.fail(pointer + "/attributes/" + a.name, "Draco refused the attribute");
    a.unique_id = static_cast<int>(mesh.attribute(id)->unique_id());
    if (a.name == "POSITION") {
      position = static_cast<int>(&a - p.attributes.data());
      position_id = id;
    }
  }
  mesh.SetNumFaces(indices.size() / 3);
  for (size_t f = 0; f < indices.size() / 3; ++f)
    mesh.SetFace(draco::FaceIndex(static_cast<uint32_t>(f)),
                 {draco::PointIndex(indices[3 * f]), draco::PointIndex(indices[3 * f + 1]), draco::PointIndex(indices[3 * f + 2])});

  draco::ExpertEncoder encoder(mesh);
  encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);      // edgebreaker would reorder the vertices
  encoder.SetSpeedOptions(0, 0);                                   // the best entropy coding; decoding stays fast
  encoder.options().SetGlobalBool("compress_connectivity", true);  // else the indices are stored raw
  const bool quantized =
      options.position_bits > 0 && position >= 0 && p.attributes[position].component_type == 5126 && p.attributes[position].components == 3;
  if (quantized) encoder.SetAttributeQuantization(position_id, options.position_bits);
  const draco::Status status = encoder.EncodeToBuffer(&p.encoded);
  if (!status.ok())
    ctx.fail(pointer, std::string("Draco could not encode the primitive: ") + status.error_msg() + " (fit without --draco)");

  // Decode it again, as a loader would, and require the same vertices in the same order.
  draco::DecoderBuffer in;
  in.Init(p.encoded.data(), p.encoded.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  const std::string again = "the Draco round trip does not reproduce the primitive (fit without --draco): ";
  if (!decoded.ok()) ctx.fail(pointer, again + decoded.status().error_msg());
  const draco::Mesh& out = *decoded.value();
  if (out.num_points() != p.count || out.num_faces() != indices.size() / 3) ctx.fail(pointer, again + "vertex or triangle count differs");
  for (draco::FaceIndex f(0); f < out.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      if (out.face(f)[c].value() != indices[3 * f.value() + c])
        ctx.fail(pointer, again + "triangle " + std::to_string(f.value()) + " differs");
  for (size_t k = 0; k < p.attributes.size(); ++k) {
    const Attribute& a = p.attributes[k];
    const draco::PointAttribute* d = out.GetAttributeByUniqueId(static_cast<uint32_t>(a.unique_id));
    if (!d || d->data_type() != draco_type(a.component_type) || d->num_components() != a.components || d->normalized() != a.normalized)
      ctx.fail(pointer + "/attributes/" + a.name, again + "the attribute's type differs");
    const bool lossy = quantized && static_cast<int>(k) == position;
    double tolerance = 0;
    if (lossy) {
      // One quantization step over the largest extent, plus float rounding.
      float lo[3] = {FLT_MAX, FLT_MAX, FLT_MAX}, hi[3] = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
      double magnitude = 0;
      for (size_t i = 0; i < p.count; ++i)
        for (int c = 0; c < 3; ++c) {
          float v;
          std::memcpy(&v, a.bytes.data() + i * 12 + 4 * c, 4);
          lo[c] = std::min(lo[c], v);
          hi[c] = std::max(hi[c], v);
          magnitude = std::max(magnitude, std::fabs(static_cast<double>(v)));
        }
      double range = 0;
      for (int c = 0; c < 3; ++c) range = std::max(range, static_cast<double>(hi[c]) - lo[c]);
      tolerance = range / ((1u << options.position_bits) - 1) + 8 * FLT_EPSILON * magnitude;
      p.pos_min.assign(3, DBL_MAX);
      p.pos_max.assign(3, -DBL_MAX);
    }
    for (size_t i = 0; i < p.count; ++i) {
      const uint8_t* got = d->GetAddressOfMappedIndex(draco::PointIndex(static_cast<uint32_t>(i)));
      const uint8_t* want = a.bytes.data() + i * a.element;
      if (!lossy) {
        if (std::memcmp(got, want, a.element) != 0)
          ctx.fail(pointer + "/attributes/" + a.name, again + "vertex " + std::to_string(i) + " differs");
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        float g, w;
        std::memcpy(&g, got + 4 * c, 4);
        std::memcpy(&w, want + 4 * c, 4);
        if (!(std::fabs(static_cast<double>(g) - w) <= tolerance))
          ctx.fail(pointer + "/attributes/POSITION", again + "vertex " + std::to_string(i) + " moved by more than one quantization step");
        p.pos_min[c] = std::min(p.pos_min[c], static_cast<double>(g));
        p.pos_max[c] = std::max(p.pos_max[c], static_cast<double>(g));
      }
    }
  }
}

// Removes bufferViews nothing references any more, renumbers the references, and cuts their bytes out
// of the buffer in 16-byte multiples (so every remaining offset keeps its alignment).
void drop_unused_views(AssetDocument& doc, const std::set<size_t>& before, const std::string& file) {
  std::set<size_t> after;
  visit_buffer_views(doc.json, &after, nullptr);
  ojson& views = doc.json["bufferViews"];
  std::vector<long> remap(views.size(), -1);
  std::vector<char> kept_byte(doc.bin.size(), 0), freed_byte(doc.bin.size(), 0);
  ojson kept = ojson::array();
  for (size_t v = 0; v < views.size(); ++v) {
    const bool drop = before.count(v) && !after.count(v);
    const std::string where = file + ": /bufferViews/" + std::to_string(v);
    const size_t offset = size_at(views[v], "byteOffset", 0, where), length = size_at(views[v], "byteLength", 0, where);
    for (size_t b = offset; b < std::min(offset + length, doc.bin.size()); ++b) (drop ? freed_byte : kept_byte)[b] = 1;
    if (drop) continue;
    remap[v] = static_cast<long>(kept.size());
    kept.push_back(views[v]);
  }
  if (kept.size() == views.size()) return;
  visit_buffer_views(doc.json, nullptr, &remap);
  // Cut each run of bytes only freed views covered.
  std::vector<std::pair<size_t, size_t>> cuts;  // (position in the old buffer, bytes removed there)
  std::vector<uint8_t> bin;
  bin.reserve(doc.bin.size());
  for (size_t b = 0; b < doc.bin.size();) {
    if (!freed_byte[b] || kept_byte[b]) {
      bin.push_back(doc.bin[b++]);
      continue;
    }
    size_t e = b;
    while (e < doc.bin.size() && freed_byte[e] && !kept_byte[e]) ++e;
    const size_t cut = (e - b) / 16 * 16;
    if (cut) cuts.emplace_back(b, cut);
    bin.insert(bin.end(), e - b - cut, 0);  // the remainder stays as zero padding
    b = e;
  }
  for (auto& v : kept) {
    const size_t offset = size_at(v, "byteOffset", 0, file);
    size_t removed = 0;
    for (const auto& [at, n] : cuts)
      if (at < offset) removed += n;
    if (removed) v["byteOffset"] = offset - removed;
  }
  views = std::move(kept);
  doc.bin = std::move(bin);
}

void add_unique(ojson& j, const char* key, const std::string& name) {
  if (!j.contains(key)) j[key] = ojson::array();
  for (const auto& e : j[key])
    if (e == name) return;
  j[key].push_back(name);
}

}  // namespace

DracoSummary draco_compress_mesh(AssetDocument& doc, int mesh, const std::string& file, const DracoOptions& options) {
  if (options.position_bits < 0 || options.position_bits > 30)
    throw Error(file + ": Draco position quantization must be 0 (none) or 1..30 bits");
  const Context ctx(doc, file);
  const ojson& meshes = member(doc.json, "meshes");
  if (mesh < 0 || static_cast<size_t>(mesh) >= meshes.size()) ctx.fail("/meshes/" + std::to_string(mesh), "the mesh does not exist");
  const std::string mesh_ptr = "/meshes/" + std::to_string(mesh);
  const ojson& mesh_json = meshes[static_cast<size_t>(mesh)];
  const ojson& prims = member(mesh_json, "primitives");
  const std::map<int, int> uses = accessor_uses(doc.json);

  // 1. Read, encode and verify every primitive; the document is not touched until all succeed.
  std::vector<Pending> pending;
  for (size_t pi = 0; pi < prims.size(); ++pi) {
    const ojson& prim = prims[pi];
    const std::string ptr = mesh_ptr + "/primitives/" + std::to_string(pi);
    if (prim.contains("extensions") && prim["extensions"].contains(kDraco)) continue;  // already compressed
    if (!member(prim, "targets").empty())
      ctx.fail(ptr + "/targets",
               "mesh " + std::to_string(mesh) +
                   (mesh_json.contains("name") && mesh_json["name"].is_string() ? " (\"" + mesh_json["name"].get<std::string>() + "\")"
                                                                                : std::string()) +
                   " has morph targets, which --draco does not compress; fit without --draco");
    if (prim.value("mode", 4) != 4) ctx.fail(ptr + "/mode", "Draco compresses triangle lists only (mode 4); fit without --draco");
    Pending p;
    p.primitive = static_cast<int>(pi);
    const ojson& attrs = prim.value("attributes", ojson::object());
    if (attrs.empty()) ctx.fail(ptr + "/attributes", "the primitive has no attributes");
    auto check_unshared = [&](int acc, const std::string& where) {
      auto u = uses.find(acc);
      if (u != uses.end() && u->second > 1)
        ctx.fail(where,
                 "accessor " + std::to_string(acc) +
                     " is also used elsewhere in the asset; Draco would take its data away from the other users (fit without --draco)");
    };
    for (const auto& [name, value] : attrs.items()) {
      if (!value.is_number_integer()) ctx.fail(ptr + "/attributes/" + name, "must be an accessor index");
      check_unshared(value.get<int>(), ptr + "/attributes/" + name);
      p.attributes.push_back(ctx.read(name, value.get<int>(), ptr + "/attributes/" + name));
      const size_t n = p.attributes.back().bytes.size() / p.attributes.back().element;
      if (p.attributes.size() == 1) p.count = n;
      if (n != p.count) ctx.fail(ptr + "/attributes/" + name, "its count differs from the other attributes'");
    }
    std::vector<uint32_t> indices;
    if (prim.contains("indices")) {
      p.indices = prim.value("indices", -1);
      check_unshared(p.indices, ptr + "/indices");
      const Attribute ia = ctx.read("(indices)", p.indices, ptr + "/indices");
      if (ia.components != 1 || ia.component_type == 5126 || ia.component_type == 5120 || ia.component_type == 5122)
        ctx.fail(ptr + "/indices", "must be SCALAR unsigned integers");
      const size_t isz = ia.element, n = ia.bytes.size() / isz;
      indices.resize(n);
      for (size_t k = 0; k < n; ++k) {
        uint32_t v = 0;
        if (isz == 1) v = ia.bytes[k];
        if (isz == 2) {
          uint16_t t;
          std::memcpy(&t, &ia.bytes[2 * k], 2);
          v = t;
        }
        if (isz == 4) std::memcpy(&v, &ia.bytes[4 * k], 4);
        if (v >= p.count)
          ctx.fail(ptr + "/indices", "index " + std::to_string(v) + " is not below the vertex count " + std::to_string(p.count));
        indices[k] = v;
      }
    } else {
      for (uint32_t k = 0; k < p.count; ++k) indices.push_back(k);  // non-indexed: vertex i in triangle i/3
    }
    if (indices.size() % 3 != 0 || indices.empty()) ctx.fail(ptr, "a triangle list needs a positive multiple of 3 indices");
    encode_and_verify(p, indices, options, ctx, ptr);
    pending.push_back(std::move(p));
  }

  DracoSummary summary;
  summary.bin_bytes_before = doc.bin.size();
  if (pending.empty()) {
    summary.bin_bytes_after = doc.bin.size();
    return summary;
  }

  // 2. Detach the accessors from their uncompressed data (no fallback), drop what nothing else uses.
  // (ordered_json objects are vectors: create the top-level keys first so references stay valid.)
  if (!doc.json.contains("bufferViews")) doc.json["bufferViews"] = ojson::array();
  std::set<size_t> before;
  visit_buffer_views(doc.json, &before, nullptr);
  ojson& accessors = doc.json["accessors"];
  auto detach = [&](int a) {
    accessors[a].erase("bufferView");
    accessors[a].erase("byteOffset");
    accessors[a].erase("sparse");  // the Draco data holds the substituted values
  };
  for (auto& p : pending) {
    for (const auto& a : p.attributes) detach(a.accessor);
    if (p.indices >= 0) detach(p.indices);
  }
  drop_unused_views(doc, before, file);

  // 3. Append the bitstreams and point the primitives at them.
  ojson& prims_out = doc.json["meshes"][mesh]["primitives"];
  for (auto& p : pending) {
    while (doc.bin.size() % 4 != 0) doc.bin.push_back(0);
    ojson view = {{"buffer", 0}, {"byteOffset", doc.bin.size()}, {"byteLength", p.encoded.size()}};
    doc.bin.insert(doc.bin.end(), p.encoded.data(), p.encoded.data() + p.encoded.size());
    doc.json["bufferViews"].push_back(view);
    ojson& prim = prims_out[p.primitive];
    if (p.indices < 0) {  // the decoder yields triangles; give them an accessor to land in
      const bool small = p.count <= 65535;
      accessors.push_back({{"componentType", small ? 5123 : 5125}, {"count", p.count}, {"type", "SCALAR"}});
      prim["indices"] = accessors.size() - 1;
    }
    ojson ids = ojson::object();
    for (const auto& a : p.attributes) {
      ids[a.name] = a.unique_id;
      if (a.name == "POSITION" && !p.pos_min.empty()) {
        accessors[a.accessor]["min"] = p.pos_min;  // the bounds of what a decoder will produce
        accessors[a.accessor]["max"] = p.pos_max;
      }
    }
    prim["extensions"][kDraco] = {{"bufferView", doc.json["bufferViews"].size() - 1}, {"attributes", ids}};
    ++summary.primitives;
  }
  add_unique(doc.json, "extensionsUsed", kDraco);
  add_unique(doc.json, "extensionsRequired", kDraco);
  if (!doc.json.contains("buffers") || doc.json["buffers"].empty()) doc.json["buffers"] = ojson::array({ojson::object()});
  doc.json["buffers"][0]["byteLength"] = doc.bin.size();
  summary.bin_bytes_after = doc.bin.size();
  return summary;
}

}  // namespace tsk
