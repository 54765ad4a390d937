#!/usr/bin/env python3
"""Inputs for tests/cli/output_safety.sh: a rig as .gltf with its buffer in data.bin and an image
skin.png (so outputs can collide with an external buffer or image), a manifest on it, and aliases of
inputs (symbolic link, hard link, `..` path).

Usage: make_output_cases.py SAMPLE_DIR OUT_DIR   (SAMPLE_DIR: a `torqueskin synth` folder)
"""
import json
import os
import shutil
import struct
import sys

sample, out = sys.argv[1:]
os.makedirs(os.path.join(out, "rig_gltf"), exist_ok=True)

# rig.glb -> rig_gltf/rig.gltf + rig_gltf/data.bin (+ an image it names, never decoded).
blob = open(os.path.join(sample, "rig.glb"), "rb").read()
json_len = struct.unpack_from("<I", blob, 12)[0]
doc = json.loads(blob[20:20 + json_len])
bin_at = 20 + json_len
bin_len = struct.unpack_from("<I", blob, bin_at)[0]
open(os.path.join(out, "rig_gltf", "data.bin"), "wb").write(blob[bin_at + 8:bin_at + 8 + bin_len])
doc["buffers"][0]["uri"] = "data.bin"
doc["images"] = [{"uri": "skin.png"}]
open(os.path.join(out, "rig_gltf", "skin.png"), "wb").write(b"\x89PNG\r\n\x1a\n")
json.dump(doc, open(os.path.join(out, "rig_gltf", "rig.gltf"), "w"))

# A manifest on the .gltf rig, its examples by absolute path.
m = json.load(open(os.path.join(sample, "manifest.json")))
m["rig"] = os.path.abspath(os.path.join(out, "rig_gltf", "rig.gltf"))
for e in m["examples"]:
    e["file"] = os.path.abspath(os.path.join(sample, e["file"]))
json.dump(m, open(os.path.join(out, "gltf_manifest.json"), "w"), indent=1)

# Aliases of the first example: a symbolic link, a hard link, and (as text) a `..` path.
first = m["examples"][0]["file"]
os.symlink(first, os.path.join(out, "example_symlink.glb"))
os.link(first, os.path.join(out, "example_hardlink.glb"))
shutil.copy(os.path.join(sample, "manifest.json"), os.path.join(out, "manifest_copy.json"))
print(first)
