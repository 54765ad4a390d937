#!/usr/bin/env python3
"""Writes the hostile-input corpus of the glTF loader: variants of one valid small .glb, one per class
of attack the hardened entry (libtorqueskin/src/io/gltf_guard.h) refuses: JSON nested 20,000 levels,
sizes that claim more bytes than exist (accessor counts, views, buffers, Draco's bufferView), files
that are not regular files (FIFO, directory), and buffer URIs that leave the asset's folder (.., %2e%2e,
absolute, file:, http:, a symlink pointing out). hostile_inputs.sh runs every command on each.

    make_hostile_corpus.py VALID.glb OUT_DIR

writes OUT_DIR/in/<case>.glb|.gltf (and OUT_DIR/outside.bin, a valid buffer outside in/), and prints
one line per case: NAME|what the error must contain. Standard library only.
"""
import copy
import json
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import read_container  # noqa: E402


def chunk(payload, kind, pad):
    while len(payload) % 4:
        payload += pad
    return struct.pack("<II", len(payload), kind) + payload


def glb(text, binary):
    body = chunk(text.encode(), 0x4E4F534A, b" ") + chunk(bytes(binary), 0x004E4942, b"\0")
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def position_accessor(doc):
    for mesh in doc["meshes"]:
        for prim in mesh["primitives"]:
            if "POSITION" in prim.get("attributes", {}):
                return prim["attributes"]["POSITION"]
    raise SystemExit("no POSITION accessor")


def main():
    valid, out = sys.argv[1], sys.argv[2]
    doc, binary, _ = read_container(valid)
    assert binary is not None and len(doc["buffers"]) == 1, "expects a GLB with one BIN buffer"
    inside = os.path.join(out, "in")
    os.makedirs(inside, exist_ok=True)
    cases = []

    def write_glb(name, d, text=None, expect=""):
        with open(os.path.join(inside, name), "wb") as f:
            f.write(glb(text if text is not None else json.dumps(d, separators=(",", ":")), binary))
        cases.append((name, expect))

    def write_gltf(name, uri, expect):
        d = copy.deepcopy(doc)
        d["buffers"][0]["uri"] = uri
        with open(os.path.join(inside, name), "w") as f:
            json.dump(d, f, separators=(",", ":"))
        cases.append((name, expect))

    pos = position_accessor(doc)

    # 1. JSON nested 20,000 levels inside extras.
    d = copy.deepcopy(doc)
    d.setdefault("asset", {})["extras"] = "@DEEP@"
    text = json.dumps(d, separators=(",", ":")).replace('"@DEEP@"', "[" * 20000 + "]" * 20000)
    write_glb("deep_extras.glb", None, text, "levels deep")

    # 2. Sizes against the bytes that exist.
    d = copy.deepcopy(doc)
    d["accessors"][pos]["count"] = 100000000
    write_glb("huge_count.glb", d, expect=f"/accessors/{pos}/count")
    d = copy.deepcopy(doc)
    d["accessors"][pos]["count"] = 2**31 - 1
    write_glb("count_near_2p31.glb", d, expect=f"/accessors/{pos}/count")
    d = copy.deepcopy(doc)
    view = d["accessors"][pos]["bufferView"]
    d["accessors"][pos]["byteOffset"] = d["accessors"][pos].get("byteOffset", 0) + d["bufferViews"][view]["byteLength"]
    write_glb("accessor_past_view.glb", d, expect=f"/accessors/{pos}/count")
    d = copy.deepcopy(doc)
    d["bufferViews"][view]["byteLength"] += len(binary)
    write_glb("view_past_buffer.glb", d, expect=f"/bufferViews/{view}")
    d = copy.deepcopy(doc)
    d["buffers"][0]["byteLength"] = len(binary) + 1000000
    write_glb("buffer_past_file.glb", d, expect="/buffers/0/byteLength")
    d = copy.deepcopy(doc)
    prim = d["meshes"][0]["primitives"][0]
    prim.setdefault("extensions", {})["KHR_draco_mesh_compression"] = {"bufferView": 9999, "attributes": {"POSITION": 0}}
    d.setdefault("extensionsUsed", []).append("KHR_draco_mesh_compression")
    write_glb("draco_view_out_of_range.glb", d, expect="/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression/bufferView")
    d = copy.deepcopy(doc)
    d["accessors"][pos]["sparse"] = {"count": d["accessors"][pos]["count"],
                                     "indices": {"bufferView": view, "byteOffset": d["bufferViews"][view]["byteLength"], "componentType": 5125},
                                     "values": {"bufferView": view}}
    write_glb("sparse_past_view.glb", d, expect=f"/accessors/{pos}/sparse/indices")

    # 3 and 4. External buffers: the valid bytes outside in/, and URIs that must not be followed.
    with open(os.path.join(out, "outside.bin"), "wb") as f:
        f.write(binary)
    fifo = os.path.join(inside, "fifo.bin")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    write_gltf("fifo_uri.gltf", "fifo.bin", "FIFO")
    os.makedirs(os.path.join(inside, "folder.bin"), exist_ok=True)
    write_gltf("directory_uri.gltf", "folder.bin", "directory")
    write_gltf("dotdot_uri.gltf", "../outside.bin", "/buffers/0/uri")
    write_gltf("percent_dotdot_uri.gltf", "%2e%2e/outside.bin", "/buffers/0/uri")
    write_gltf("absolute_uri.gltf", os.path.abspath(os.path.join(out, "outside.bin")), "/buffers/0/uri")
    write_gltf("file_uri.gltf", "file://" + os.path.abspath(os.path.join(out, "outside.bin")), "/buffers/0/uri")
    write_gltf("http_uri.gltf", "http://example.com/outside.bin", "/buffers/0/uri")
    link = os.path.join(inside, "link.bin")
    if not os.path.lexists(link):
        os.symlink(os.path.join("..", "outside.bin"), link)
    write_gltf("symlink_out_uri.gltf", "link.bin", "/buffers/0/uri")

    for name, expect in cases:
        print(f"{name}|{expect}")


if __name__ == "__main__":
    main()
