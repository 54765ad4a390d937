#!/usr/bin/env python3
"""Writes the "silent wrong results" corpus: variants of one valid small fitted .glb that every loader
once took without a word and turned into wrong output. Classes: pose or example files lacking skin
joints (one renamed, all unnamed, no nodes at all), non-finite inputs (NaN / infinity in the
inverse-bind matrices, positions, weights, node transforms) and finite inputs whose result overflows
(a huge node scale), and fitted assets edited by another tool after the fit (vertices reordered,
indices altered). silent_wrong.sh runs the commands on each.

    make_silent_wrong_corpus.py VALID.glb OUT_DIR

writes OUT_DIR/<case>.glb and prints one line per case: NAME|ROLES|what the error must contain|OTHER,
where OTHER (COMMAND=TEXT;...) gives the text instead for a command that says it in other words (lint's
codes, preview's render limit), and
ROLES (comma-separated) say what the file stands for; silent_wrong.sh gives it to every command that
takes such a file: pose (a pose file: pose --pose, preview --pose), model (a fitted asset: pose,
inspect, bench, lint, preview), rig (a manifest's rig: fit, eval; synth --from), example (a manifest's
first example: fit, eval), preview (preview --pose only). Standard library only.
"""
import copy
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_hostile_corpus import glb  # noqa: E402
from tsk_gltf import read_container  # noqa: E402


def element_offset(doc, accessor, element):
    """Byte offset in the BIN chunk of component 0 of `element` of a tightly packed FLOAT accessor."""
    acc = doc["accessors"][accessor]
    assert acc["componentType"] == 5126 and "sparse" not in acc
    view = doc["bufferViews"][acc["bufferView"]]
    components = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc["type"]]
    stride = view.get("byteStride", 4 * components)
    return view.get("byteOffset", 0) + acc.get("byteOffset", 0) + element * stride


def skinned_primitive(doc):
    for node in doc["nodes"]:
        if "mesh" in node and "skin" in node:
            return node, doc["meshes"][node["mesh"]]["primitives"][0]
    raise SystemExit("no skinned mesh node")


def main():
    valid, out = sys.argv[1], sys.argv[2]
    doc, binary, _ = read_container(valid)
    os.makedirs(out, exist_ok=True)
    mesh_node, prim = skinned_primitive(doc)
    skin = doc["skins"][mesh_node["skin"]]
    cases = []

    def write(name, roles, expect, d, data=None, text=None, other=""):
        with open(os.path.join(out, name), "wb") as f:
            f.write(glb(text if text is not None else json.dumps(d, separators=(",", ":")), data if data is not None else binary))
        cases.append((name, roles, expect, other))

    # Missing joints: one skin joint renamed, every node unnamed, no nodes at all.
    d = copy.deepcopy(doc)
    d["nodes"][skin["joints"][-1]]["name"] = "not_a_joint_of_the_rig"
    write("joint_renamed.glb", "pose,example", "lacks 1 of the rig's", d)
    d = copy.deepcopy(doc)
    for node in d["nodes"]:
        node.pop("name", None)
    write("joints_unnamed.glb", "pose,example", "lacks", d)
    with open(os.path.join(out, "no_nodes.gltf"), "w") as f:
        json.dump({"asset": {"version": "2.0"}, "nodes": []}, f)
    cases.append(("no_nodes.gltf", "pose", "lacks", ""))

    # Non-finite accessor data, at the place each is read.
    def with_value(accessor, element, value):
        data = bytearray(binary)
        struct.pack_into("<f", data, element_offset(doc, accessor, element), value)
        return bytes(data)

    write("nan_inverse_bind.glb", "model,rig", "/skins/0/inverseBindMatrices", doc, with_value(skin["inverseBindMatrices"], 1, math.nan),
          other="lint=ACCESSOR_INVALID_FLOAT")
    # An index out of range where it is read (inspect_fuzzer found this one reaching users as raw
    # std::out_of_range text).
    d = copy.deepcopy(doc)
    d["skins"][mesh_node["skin"]]["inverseBindMatrices"] = len(d["accessors"])
    write("inverse_bind_index.glb", "model,rig", "/skins/0/inverseBindMatrices: accessor", d, other="lint=UNRESOLVED_REFERENCE")
    write("inf_position.glb", "model,rig,example", "/attributes/POSITION", doc, with_value(prim["attributes"]["POSITION"], 3, math.inf),
          other="lint=ACCESSOR_INVALID_FLOAT")
    write("nan_weight.glb", "model,rig", "/attributes/WEIGHTS_0", doc, with_value(prim["attributes"]["WEIGHTS_0"], 2, math.nan),
          other="lint=ACCESSOR_INVALID_FLOAT")

    # Non-finite node transforms: JSON has no NaN, and 1e999 is refused as it is parsed.
    node = skin["joints"][-1]
    d = copy.deepcopy(doc)
    d["nodes"][node].pop("matrix", None)
    d["nodes"][node]["translation"] = [1.0, 0.0, 0.0]
    text = json.dumps(d, separators=(",", ":")).replace("[1.0,0.0,0.0]", "[1e999,0.0,0.0]", 1)
    write("inf_translation.glb", "pose,model,rig,example", "1e999", None, text=text, other="lint=INVALID_JSON")

    # Finite but overflowing: a pose scaling a joint by 1e38 gives float positions of infinity.
    d = copy.deepcopy(doc)
    d["nodes"][node].pop("matrix", None)
    d["nodes"][node]["scale"] = [1e38, 1e38, 1e38]
    write("huge_scale.glb", "pose", "not a finite number", d, other="preview=beyond 1e6 m")  # preview's limit comes first
    d["nodes"][node]["scale"] = [1e7, 1e7, 1e7]  # finite in float, but no limb: Embree's arithmetic fails
    write("far_scale.glb", "preview", "beyond 1e6 m", d)

    # Stale extensions: another tool's edit after the fit. Two vertices swapped (in every attribute and
    # the indices), and two triangles of the index list swapped.
    def raw_elements(accessor):
        acc = doc["accessors"][accessor]
        size = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}[acc["componentType"]]
        element = size * {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[acc["type"]]
        view = doc["bufferViews"][acc["bufferView"]]
        base = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        return base, view.get("byteStride", element), element, size

    def swap(data, accessor, i, j, block=1):
        base, stride, element, _ = raw_elements(accessor)
        a, b = base + i * stride, base + j * stride
        n = block * element if stride == element else element
        data[a:a + n], data[b:b + n] = data[b:b + n], data[a:a + n]

    last = doc["accessors"][prim["attributes"]["POSITION"]]["count"] - 1
    data = bytearray(binary)
    for accessor in prim["attributes"].values():
        swap(data, accessor, 0, last)
    base, stride, element, size = raw_elements(prim["indices"])
    code = {1: "B", 2: "H", 4: "I"}[size]
    count = doc["accessors"][prim["indices"]]["count"]
    for k in range(count):
        v = struct.unpack_from("<" + code, data, base + k * stride)[0]
        if v in (0, last):
            struct.pack_into("<" + code, data, base + k * stride, last if v == 0 else 0)
    write("vertices_reordered.glb", "model", "after fitting", doc, bytes(data))
    data = bytearray(binary)
    swap(data, prim["indices"], 0, 3, block=3)
    write("indices_altered.glb", "model", "TSK_TRIANGLES_MISMATCH", doc, bytes(data))

    # Rigs fit refuses, which synth --from must refuse too: a zero inverse-bind matrix, every triangle collapsed.
    data = bytearray(binary)
    for k in range(16):
        struct.pack_into("<f", data, element_offset(doc, skin["inverseBindMatrices"], 0) + 4 * k, 0.0)
    write("zero_inverse_bind.glb", "rig", "inverseBindMatrices", doc, bytes(data))
    data = bytearray(binary)
    base, stride, element, size = raw_elements(prim["indices"])
    for k in range(count):
        struct.pack_into("<" + code, data, base + k * stride, 0)
    write("triangles_collapsed.glb", "rig", "no triangle with a non-zero area", doc, bytes(data))

    # An example whose mesh is split into two primitives of the same total vertex count.
    d = copy.deepcopy(doc)
    half = d["accessors"][prim["attributes"]["POSITION"]]["count"] // 2
    halves = [{}, {}]
    for attribute, accessor in prim["attributes"].items():
        acc = d["accessors"][accessor]
        base, stride, element, _ = raw_elements(accessor)
        first, second = dict(acc, count=half), dict(acc, count=acc["count"] - half)
        second["byteOffset"] = acc.get("byteOffset", 0) + stride * half
        for part, piece in zip(halves, (first, second)):
            piece.pop("min", None)
            piece.pop("max", None)
            d["accessors"].append(piece)
            part[attribute] = len(d["accessors"]) - 1
    mesh = d["meshes"][mesh_node["mesh"]]
    mesh["primitives"] = [{"attributes": halves[0], "mode": 4}, {"attributes": halves[1], "mode": 4}]
    mesh_node.get("extensions", {}).pop("TSK_torque_skinning", None)
    for node in d["nodes"]:
        node.pop("extensions", None)
    d.pop("extensionsUsed", None)
    write("primitives_split.glb", "example", "split at other vertices", d)

    for name, roles, expect, other in cases:
        print(f"{name}|{roles}|{expect}|{other}")


if __name__ == "__main__":
    main()
