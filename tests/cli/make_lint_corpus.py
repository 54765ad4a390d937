#!/usr/bin/env python3
"""Writes the broken-asset corpus of `torqueskin lint`: variants of one valid fitted .glb, each with one
kind of damage (container, JSON, buffers and accessors, core skin data, the TSK_torque_skinning
extension and its numbers), into a folder. lint_corpus.sh holds what lint must say about each.

    make_lint_corpus.py VALID_FIT.glb OUT_DIR      writes OUT_DIR/<case>.glb|.gltf, prints the case names

Standard library only.
"""
import copy
import json
import os
import struct
import sys

EXT = "TSK_torque_skinning"
FORMATS = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


def read_glb(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(data), "not a valid GLB: " + path
    jlen, jtype = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20:20 + jlen])
    at = 20 + jlen
    blen, btype = struct.unpack_from("<II", data, at)
    return doc, bytearray(data[at + 8:at + 8 + blen])


def chunk(payload, kind, pad):
    while len(payload) % 4:
        payload += pad
    return struct.pack("<II", len(payload), kind) + payload


def pack(doc, binary, json_text=None, chunks=None):
    """A GLB from a document (or raw JSON text) and a BIN chunk; `chunks` overrides the chunk list."""
    text = (json_text if json_text is not None else json.dumps(doc, separators=(",", ":"))).encode()
    parts = chunks if chunks is not None else [chunk(text, 0x4E4F534A, b" "), chunk(bytes(binary), 0x004E4942, b"\0")]
    body = b"".join(parts)
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


class Asset:
    def __init__(self, doc, binary):
        self.doc, self.bin = doc, binary
        self.node = next(i for i, n in enumerate(doc["nodes"]) if EXT in n.get("extensions", {}))
        self.ext = doc["nodes"][self.node]["extensions"][EXT]

    def glb(self):
        return pack(self.doc, self.bin)

    def layout(self, index):
        a = self.doc["accessors"][index]
        v = self.doc["bufferViews"][a["bufferView"]]
        nc = COMPONENTS[a["type"]]
        fmt = FORMATS[a["componentType"]]
        size = struct.calcsize(fmt)
        offset = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        stride = v.get("byteStride", size * nc)
        return offset, fmt, size, nc, a["count"], stride

    def values(self, index):
        offset, fmt, size, nc, count, stride = self.layout(index)
        return [struct.unpack_from("<" + fmt, self.bin, offset + i * stride + c * size)[0] for i in range(count) for c in range(nc)]

    def put(self, index, k, value):
        offset, fmt, size, nc, count, stride = self.layout(index)
        struct.pack_into("<" + fmt, self.bin, offset + (k // nc) * stride + (k % nc) * size, value)

    def acc(self, *path):
        obj = self.ext
        for p in path:
            obj = obj[p]
        return obj


CASES = []


def case(name, ext=".glb"):
    def register(fn):
        CASES.append((name, ext, fn))
        return fn
    return register


# --- Container --------------------------------------------------------------------------------
@case("glb_empty_file")
def _(a):
    return b""


@case("glb_truncated_header")
def _(a):
    return a.glb()[:10]


@case("glb_bad_magic")
def _(a):
    return b"glTX" + a.glb()[4:]


@case("glb_bad_version")
def _(a):
    data = bytearray(a.glb())
    struct.pack_into("<I", data, 4, 1)
    return bytes(data)


@case("glb_length_mismatch")
def _(a):
    data = bytearray(a.glb())
    struct.pack_into("<I", data, 8, len(data) + 4)
    return bytes(data)


@case("glb_truncated_half")
def _(a):
    data = a.glb()
    return data[:len(data) // 2]


@case("glb_chunk_unaligned")
def _(a):
    text = json.dumps(a.doc, separators=(",", ":")).encode()
    if len(text) % 4 == 0:
        text += b"\n"
    raw = struct.pack("<II", len(text), 0x4E4F534A) + text  # no padding
    return pack(None, None, chunks=[raw, chunk(bytes(a.bin), 0x004E4942, b"\0")])


@case("glb_bin_first")
def _(a):
    text = json.dumps(a.doc, separators=(",", ":")).encode()
    return pack(None, None, chunks=[chunk(bytes(a.bin), 0x004E4942, b"\0"), chunk(text, 0x4E4F534A, b" ")])


@case("glb_missing_bin")
def _(a):
    text = json.dumps(a.doc, separators=(",", ":")).encode()
    return pack(None, None, chunks=[chunk(text, 0x4E4F534A, b" ")])


@case("glb_unknown_chunk")  # a warning only
def _(a):
    text = json.dumps(a.doc, separators=(",", ":")).encode()
    return pack(None, None, chunks=[chunk(text, 0x4E4F534A, b" "), chunk(bytes(a.bin), 0x004E4942, b"\0"), chunk(b"abcd", 0x58595A57, b"\0")])


# --- JSON text ---------------------------------------------------------------------------------
@case("json_syntax_error")
def _(a):
    a.doc["extras"] = "SYNTAX"
    return pack(None, a.bin, json_text=json.dumps(a.doc, indent=1).replace('"SYNTAX"', "[1,, 2]"))


@case("json_bare_nan")
def _(a):
    a.acc("torque")["min"] = float("nan")  # Python writes the invalid JSON literal NaN
    return pack(None, a.bin, json_text=json.dumps(a.doc))


@case("json_number_overflow")
def _(a):
    a.acc("torque")["max"] = "OVERFLOW"
    return pack(None, a.bin, json_text=json.dumps(a.doc).replace('"OVERFLOW"', "1e400"))


@case("json_too_deep")
def _(a):
    a.doc["extras"] = "DEEP"
    return pack(None, a.bin, json_text=json.dumps(a.doc).replace('"DEEP"', "[" * 200 + "]" * 200))


@case("json_not_json", ext=".gltf")
def _(a):
    return b"\x00\x01 this is not JSON \xff\xfe"


@case("json_root_array", ext=".gltf")
def _(a):
    return b"[1, 2, 3]"


@case("json_string_nan")
def _(a):
    a.acc("torque")["min"] = "NaN"
    return a.glb()


@case("json_number_1e39")
def _(a):
    a.acc("blend")["rotation"][0] = 1e39
    return a.glb()


@case("json_integer_as_float")
def _(a):
    a.ext["skin"] = 0.0
    return a.glb()


# --- Buffers, views, accessors -------------------------------------------------------------------
@case("buffer_longer_than_bin")
def _(a):
    a.doc["buffers"][0]["byteLength"] += 4096
    return a.glb()


@case("view_past_buffer")
def _(a):
    a.doc["bufferViews"][-1]["byteLength"] += 1 << 20
    return a.glb()


@case("accessor_past_view")
def _(a):
    a.doc["accessors"][a.acc("surface", "weldMap")]["count"] += 1
    return a.glb()


@case("accessor_misaligned")
def _(a):
    a.doc["accessors"][a.acc("surface", "restPositions")]["byteOffset"] = 2
    return a.glb()


@case("accessor_invalid_component_type")
def _(a):
    a.doc["accessors"][a.acc("poisson", "freeVertices")]["componentType"] = 5124
    return a.glb()


@case("accessor_normalized_uint")
def _(a):
    a.doc["accessors"][a.acc("surface", "weldMap")]["normalized"] = True
    return a.glb()


@case("gltf_missing_bin", ext=".gltf")
def _(a):
    a.doc["buffers"][0]["uri"] = "does_not_exist.bin"
    return json.dumps(a.doc).encode()


@case("gltf_bad_data_uri", ext=".gltf")
def _(a):
    a.doc["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"
    return json.dumps(a.doc).encode()


# --- Core skinning --------------------------------------------------------------------------------
def attributes(a):
    return a.doc["meshes"][a.doc["nodes"][a.node]["mesh"]]["primitives"][0]["attributes"]


@case("core_joints_index_oob")
def _(a):
    a.put(attributes(a)["JOINTS_0"], 0, 200)
    return a.glb()


@case("core_joints_duplicate")
def _(a):
    at = attributes(a)
    for k, v in enumerate([1, 1, 0, 0]):
        a.put(at["JOINTS_0"], k, v)
    for k, v in enumerate([0.5, 0.5, 0.0, 0.0]):
        a.put(at["WEIGHTS_0"], k, v)
    return a.glb()


@case("core_weights_negative")
def _(a):
    at = attributes(a)
    for k, v in enumerate([0, 1, 0, 0]):
        a.put(at["JOINTS_0"], k, v)
    for k, v in enumerate([1.5, -0.5, 0.0, 0.0]):
        a.put(at["WEIGHTS_0"], k, v)
    return a.glb()


@case("core_weights_not_normalized")
def _(a):
    for k, v in enumerate([0.7, 0.0, 0.0, 0.0]):
        a.put(attributes(a)["WEIGHTS_0"], k, v)
    return a.glb()


@case("core_position_nan")
def _(a):
    a.put(attributes(a)["POSITION"], 4, float("nan"))
    return a.glb()


@case("core_indices_oob")
def _(a):
    prim = a.doc["meshes"][a.doc["nodes"][a.node]["mesh"]]["primitives"][0]
    a.put(prim["indices"], 0, 60000)
    return a.glb()


@case("core_ibm_wrong_format")
def _(a):
    a.doc["accessors"][a.doc["skins"][0]["inverseBindMatrices"]]["type"] = "MAT3"
    return a.glb()


@case("core_ibm_wrong_count")
def _(a):
    a.doc["accessors"][a.doc["skins"][0]["inverseBindMatrices"]]["count"] -= 1
    return a.glb()


@case("core_ibm_singular")
def _(a):
    for k in range(16):
        a.put(a.doc["skins"][0]["inverseBindMatrices"], k, 0.0)
    return a.glb()


@case("core_skinned_mesh_without_skin")
def _(a):
    del a.doc["nodes"][a.node]["skin"]
    return a.glb()


@case("core_node_loop")
def _(a):
    joints = a.doc["skins"][0]["joints"]
    a.doc["nodes"][joints[-1]].setdefault("children", []).append(joints[0])
    return a.glb()


@case("core_node_two_parents")
def _(a):
    joints = a.doc["skins"][0]["joints"]
    a.doc["nodes"][joints[0]].setdefault("children", []).append(joints[-1])
    return a.glb()


# --- The extension: placement and schema ------------------------------------------------------------
@case("ext_missing")
def _(a):
    del a.doc["nodes"][a.node]["extensions"][EXT]
    return a.glb()


@case("ext_undeclared")
def _(a):
    a.doc["extensionsUsed"].remove(EXT)
    return a.glb()


@case("ext_required")  # a warning only
def _(a):
    a.doc["extensionsRequired"] = [EXT]
    return a.glb()


@case("ext_misplaced")
def _(a):
    mesh = a.doc["meshes"][a.doc["nodes"][a.node]["mesh"]]
    mesh.setdefault("extensions", {})[EXT] = copy.deepcopy(a.ext)
    return a.glb()


@case("ext_not_object")
def _(a):
    a.doc["nodes"][a.node]["extensions"][EXT] = [1, 2]
    return a.glb()


@case("ext_unknown_property")  # an info only
def _(a):
    a.ext["futureProperty"] = {"x": 1}
    return a.glb()


@case("ext_version_3")
def _(a):
    a.ext["version"] = 3
    return a.glb()


# Layout version 2 (several torque channels) on a one-channel object: its `torques` is missing.
@case("ext_version_2_without_torques")
def _(a):
    a.ext["version"] = 2
    return a.glb()


@case("ext_formulation_unknown")
def _(a):
    a.ext["formulation"] = "linear"
    return a.glb()


@case("ext_terms_unknown")
def _(a):
    a.acc("features")["terms"] = "linear"
    return a.glb()


@case("ext_deleted_surface")
def _(a):
    del a.ext["surface"]
    return a.glb()


@case("ext_deleted_factor")
def _(a):
    del a.ext["poisson"]["factor"]
    return a.glb()


@case("ext_deleted_torque_min")
def _(a):
    del a.ext["torque"]["min"]
    return a.glb()


@case("ext_deleted_weld_map")
def _(a):
    del a.ext["surface"]["weldMap"]
    return a.glb()


@case("ext_paper_without_frames")
def _(a):
    a.ext["formulation"] = "paper"
    a.ext["predictors"].pop("frames", None)
    return a.glb()


@case("ext_skin_unresolved")
def _(a):
    a.ext["skin"] = 7
    return a.glb()


@case("ext_skin_mismatch")
def _(a):
    a.doc["skins"].append(copy.deepcopy(a.doc["skins"][0]))
    a.ext["skin"] = len(a.doc["skins"]) - 1
    return a.glb()


@case("ext_torque_range_empty")
def _(a):
    a.acc("torque")["min"] = a.acc("torque")["max"]
    return a.glb()


@case("ext_torque_joint_not_in_skin")
def _(a):
    a.doc["nodes"].append({"name": "loose"})
    a.doc["scenes"][0]["nodes"].append(len(a.doc["nodes"]) - 1)
    a.acc("torque")["joint"] = len(a.doc["nodes"]) - 1
    return a.glb()


@case("ext_torque_joint_out_of_range")
def _(a):
    a.acc("torque")["joint"] = 999
    return a.glb()


@case("ext_quaternion_not_unit")
def _(a):
    a.acc("features")["restRotations"][0] = [0.0, 0.5, 0.0, 0.5]
    return a.glb()


@case("ext_quaternion_three_numbers")
def _(a):
    a.acc("features")["restRotations"][0] = a.acc("features")["restRotations"][0][:3]
    return a.glb()


@case("ext_feature_joint_duplicate")
def _(a):
    f = a.acc("features")
    f["joints"].append(f["joints"][0])
    f["restRotations"].append(f["restRotations"][0])
    return a.glb()


@case("ext_feature_count_wrong")
def _(a):
    a.acc("predictors")["featureCount"] += 1
    return a.glb()


@case("ext_blend_five_coefficients")
def _(a):
    a.acc("blend")["rotation"] = [0.0, 1.0, 0.0, 0.0, 0.0]
    return a.glb()


# --- The extension's accessors ---------------------------------------------------------------------
@case("acc_weld_map_count_minus_one")
def _(a):
    a.doc["accessors"][a.acc("surface", "weldMap")]["count"] -= 1
    return a.glb()


@case("acc_areas_count_minus_one")
def _(a):
    a.doc["accessors"][a.acc("poisson", "areas")]["count"] -= 1
    return a.glb()


@case("acc_predictors_count_minus_one")
def _(a):
    a.doc["accessors"][a.acc("predictors", "max")]["count"] -= 1
    return a.glb()


@case("acc_weld_map_wrong_component_type")
def _(a):
    acc = a.doc["accessors"][a.acc("surface", "weldMap")]
    acc["componentType"] = 5123  # same bytes read as twice as many shorts: count stays in bounds
    return a.glb()


@case("acc_rest_positions_scalar")
def _(a):
    a.doc["accessors"][a.acc("surface", "restPositions")]["type"] = "SCALAR"
    return a.glb()


@case("acc_areas_sparse")
def _(a):
    areas = a.doc["accessors"][a.acc("poisson", "areas")]
    reps = a.doc["accessors"][a.acc("surface", "representatives")]
    areas["sparse"] = {"count": 1, "indices": {"bufferView": reps["bufferView"], "componentType": 5125},
                       "values": {"bufferView": areas["bufferView"]}}
    return a.glb()


@case("acc_weld_map_unresolved")
def _(a):
    a.acc("surface")["weldMap"] = 9999
    return a.glb()


@case("acc_predictor_inf")
def _(a):
    a.put(a.acc("predictors", "min"), 3, float("inf"))
    return a.glb()


@case("acc_view_with_stride")
def _(a):
    view = a.doc["bufferViews"][a.doc["accessors"][a.acc("poisson", "areas")]["bufferView"]]
    view["byteStride"] = 4
    return a.glb()


# --- The extension's contents ----------------------------------------------------------------------
@case("data_weld_map_out_of_range")
def _(a):
    a.put(a.acc("surface", "weldMap"), 3, a.acc("surface", "vertexCount"))
    return a.glb()


@case("data_representative_wrong")
def _(a):
    reps = a.values(a.acc("surface", "representatives"))
    a.put(a.acc("surface", "representatives"), 1, reps[0])
    return a.glb()


@case("data_weld_position_moved")
def _(a):
    weld = a.values(a.acc("surface", "weldMap"))
    reps = a.values(a.acc("surface", "representatives"))
    seam = next(v for v, w in enumerate(weld) if reps[w] != v)  # a seam copy, not its representative
    pos = attributes(a)["POSITION"]
    a.put(pos, 3 * seam, a.values(pos)[3 * seam] + 0.01)
    return a.glb()


@case("data_triangle_out_of_range")
def _(a):
    a.put(a.acc("surface", "triangles"), 0, a.acc("surface", "vertexCount") + 5)
    return a.glb()


@case("data_triangle_degenerate")
def _(a):
    tris = a.values(a.acc("surface", "triangles"))
    a.put(a.acc("surface", "triangles"), 1, tris[0])
    return a.glb()


@case("data_free_not_ascending")
def _(a):
    free = a.values(a.acc("poisson", "freeVertices"))
    a.put(a.acc("poisson", "freeVertices"), 0, free[1])
    a.put(a.acc("poisson", "freeVertices"), 1, free[0])
    return a.glb()


@case("data_active_set_mismatch")
def _(a):
    active = a.values(a.acc("poisson", "activeTriangles"))
    k = next(i for i in range(len(active) - 1) if active[i] + 1 < active[i + 1])  # a gap: the next triangle has no free corner
    a.put(a.acc("poisson", "activeTriangles"), k, active[k] + 1)
    return a.glb()


@case("data_area_zero")
def _(a):
    a.put(a.acc("poisson", "areas"), 0, 0.0)
    return a.glb()


@case("data_area_scaled")
def _(a):
    a.put(a.acc("poisson", "areas"), 0, a.values(a.acc("poisson", "areas"))[0] * 1.5)
    return a.glb()


@case("data_incidence_offsets_decrease")
def _(a):
    off = a.values(a.acc("poisson", "incidenceOffsets"))
    a.put(a.acc("poisson", "incidenceOffsets"), 2, off[1] - 1 if off[1] > 0 else 0)
    a.put(a.acc("poisson", "incidenceOffsets"), 1, off[2])
    return a.glb()


@case("data_incidence_corner_3")
def _(a):
    a.put(a.acc("poisson", "incidenceCorners"), 0, 3)
    return a.glb()


@case("data_rest_frame_scaled")
def _(a):
    frames = a.acc("predictors", "restFrameInverses")
    for k in range(9):
        a.put(frames, k, a.values(frames)[k] * 2.0)
    return a.glb()


@case("data_rest_position_moved")
def _(a):
    # Move an anchor that no active triangle touches: only the smoke checks can tell.
    tris = a.values(a.acc("surface", "triangles"))
    active = a.values(a.acc("poisson", "activeTriangles"))
    touched = set(a.values(a.acc("poisson", "freeVertices")))
    for t in active:
        touched.update(tris[3 * t:3 * t + 3])
    v = next(w for w in range(a.acc("surface", "vertexCount")) if w not in touched)
    rest = a.acc("surface", "restPositions")
    a.put(rest, 3 * v + 1, a.values(rest)[3 * v + 1] + 0.05)
    return a.glb()


@case("data_predictors_scaled")
def _(a):
    pmin = a.acc("predictors", "min")
    values = a.values(pmin)
    for k, x in enumerate(values):
        a.put(pmin, k, x * 3.0 + 0.5)
    return a.glb()


# --- The factor -------------------------------------------------------------------------------------------
@case("factor_size_wrong")
def _(a):
    a.acc("poisson", "factor")["size"] += 1
    return a.glb()


@case("factor_permutation_repeats")
def _(a):
    perm = a.values(a.acc("poisson", "factor", "permutation"))
    a.put(a.acc("poisson", "factor", "permutation"), 1, perm[0])
    return a.glb()


@case("factor_column_pointers_flat")
def _(a):
    cp = a.values(a.acc("poisson", "factor", "columnPointers"))
    a.put(a.acc("poisson", "factor", "columnPointers"), 1, cp[0])
    return a.glb()


@case("factor_pivot_negative")
def _(a):
    a.put(a.acc("poisson", "factor", "values"), 0, -1.0)
    return a.glb()


@case("factor_row_not_ascending")
def _(a):
    cp = a.values(a.acc("poisson", "factor", "columnPointers"))
    rows = a.values(a.acc("poisson", "factor", "rowIndices"))
    j = next(j for j in range(len(cp) - 1) if cp[j + 1] - cp[j] >= 3)
    a.put(a.acc("poisson", "factor", "rowIndices"), cp[j] + 1, rows[cp[j] + 2])
    a.put(a.acc("poisson", "factor", "rowIndices"), cp[j] + 2, rows[cp[j] + 1])
    return a.glb()


@case("factor_value_perturbed")
def _(a):
    cp = a.values(a.acc("poisson", "factor", "columnPointers"))
    values = a.values(a.acc("poisson", "factor", "values"))
    diagonal = set(cp[:-1])
    k = max((i for i in range(len(values)) if i not in diagonal), key=lambda i: abs(values[i]))
    a.put(a.acc("poisson", "factor", "values"), k, values[k] * 1.1)
    return a.glb()


# --- Animations (KHR_animation_pointer on the torque) -------------------------------------------
def add_floats(a, values, type_):
    """Appends a FLOAT accessor over `values` to the asset; returns its index."""
    while len(a.bin) % 4:
        a.bin.append(0)
    offset = len(a.bin)
    a.bin += struct.pack("<%df" % len(values), *values)
    a.doc["buffers"][0]["byteLength"] = len(a.bin)
    a.doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(values)})
    acc = {"bufferView": len(a.doc["bufferViews"]) - 1, "componentType": 5126, "count": len(values) // COMPONENTS[type_], "type": type_}
    if type_ == "SCALAR" and all(v == v for v in values):
        acc["min"], acc["max"] = [min(values)], [max(values)]
    a.doc["accessors"].append(acc)
    return len(a.doc["accessors"]) - 1


def torque_clip(a, times=(0.0, 1.0), torques=None, pointer=None, output_type="SCALAR", output=None):
    """A valid clip (the torque joint turning and its torque rising), with one part replaceable."""
    t = a.ext["torque"]
    joint = t["joint"]
    torques = list(torques if torques is not None else [t["min"], t["max"]])
    rest = a.doc["nodes"][joint].get("rotation", [0, 0, 0, 1])
    ti = add_floats(a, list(times), "SCALAR")
    ri = add_floats(a, list(rest) * len(times), "VEC4")
    qi = add_floats(a, output if output is not None else torques, output_type)
    pointer = pointer or "/nodes/%d/extensions/%s/torque/value" % (a.node, EXT)
    a.doc["animations"] = [{
        "name": "curl",
        "samplers": [{"input": ti, "output": ri}, {"input": ti, "output": qi}],
        "channels": [{"sampler": 0, "target": {"node": joint, "path": "rotation"}},
                     {"sampler": 1, "target": {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": pointer}}}}],
    }]
    used = a.doc.setdefault("extensionsUsed", [])
    if "KHR_animation_pointer" not in used:
        used.append("KHR_animation_pointer")
    return a.doc["animations"][0]


@case("anim_valid")
def _(a):
    torque_clip(a)
    return a.glb()


@case("anim_pointer_channel_missing")
def _(a):
    torque_clip(a, pointer="/nodes/%d/extensions/%s/torques/2/value" % (a.node, EXT))
    return a.glb()


@case("anim_pointer_not_a_form")
def _(a):
    torque_clip(a, pointer="/nodes/%d/extensions/%s/torque/max" % (a.node, EXT))
    return a.glb()


@case("anim_pointer_node_without_extension")
def _(a):
    torque_clip(a, pointer="/nodes/%d/extensions/%s/torque/value" % (a.ext["torque"]["joint"], EXT))
    return a.glb()


@case("anim_torque_output_vec3")
def _(a):
    torque_clip(a, output=[0.0] * 6, output_type="VEC3")
    return a.glb()


@case("anim_torque_out_of_range")
def _(a):
    torque_clip(a, torques=[a.ext["torque"]["min"], a.ext["torque"]["max"] + 100.0])
    return a.glb()


@case("anim_torque_nan")
def _(a):
    torque_clip(a, torques=[a.ext["torque"]["min"], float("nan")])
    return a.glb()


@case("anim_times_not_increasing")
def _(a):
    torque_clip(a, times=(0.0, 1.0, 1.0), torques=[a.ext["torque"]["min"]] * 3)
    return a.glb()


@case("anim_channel_duplicate")
def _(a):
    clip = torque_clip(a)
    clip["channels"].append(copy.deepcopy(clip["channels"][1]))
    return a.glb()


@case("anim_morph_weights")
def _(a):
    clip = torque_clip(a)
    clip["samplers"].append({"input": clip["samplers"][0]["input"], "output": add_floats(a, [0.0, 1.0], "SCALAR")})
    clip["channels"].append({"sampler": 2, "target": {"node": a.node, "path": "weights"}})
    return a.glb()


@case("anim_pointer_required")
def _(a):
    torque_clip(a)
    a.doc["extensionsRequired"] = a.doc.get("extensionsRequired", []) + ["KHR_animation_pointer"]
    return a.glb()


@case("anim_pointer_undeclared")
def _(a):
    torque_clip(a)
    a.doc["extensionsUsed"].remove("KHR_animation_pointer")
    return a.glb()


@case("ext_torque_value_out_of_range")
def _(a):
    a.ext["torque"]["value"] = a.ext["torque"]["max"] + 1.0
    return a.glb()


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    doc, binary = read_glb(sys.argv[1])
    os.makedirs(sys.argv[2], exist_ok=True)
    for name, ext, fn in CASES:
        data = fn(Asset(copy.deepcopy(doc), bytearray(binary)))
        with open(os.path.join(sys.argv[2], name + ext), "wb") as f:
            f.write(data)
        print(name + ext)


if __name__ == "__main__":
    main()
