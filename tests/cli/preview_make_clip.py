"""Adds animation clips to a fitted asset (.glb) for the preview contact-sheet test.

Usage: preview_make_clip.py FITTED.glb EXAMPLES_DIR JOINT OUT.glb

Clip 0 "curl": JOINT's rotation from its rest rotation to that of the most flexed example in
EXAMPLES_DIR and back (keys at 0, 1.5, 3 s, LINEAR), and the torque (KHR_animation_pointer at
/nodes/N/extensions/TSK_torque_skinning/torque/value, or every .../torques/K/value of a layout-2
model) from the minimum to the maximum and back at the same keys. Clip 1 "hold": the torque alone,
STEP, at the maximum from 1 s.
Written with this script's own GLB writer (tsk_gltf reads it), independent of torqueskin.
"""

import glob
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402


def quat_angle(a, b):
    dot = abs(sum(x * y for x, y in zip(a, b)))
    return 2.0 * math.acos(min(1.0, dot))


def node_rotation(asset_json, name):
    for n in asset_json["nodes"]:
        if n.get("name") == name:
            return n.get("rotation", [0.0, 0.0, 0.0, 1.0])
    raise SystemExit(f"no node named {name}")


def main():
    fitted, examples, joint, out = sys.argv[1:5]
    asset = tsk_gltf.Asset(fitted)
    doc = asset.json
    rest = node_rotation(doc, joint)
    bent = max((node_rotation(tsk_gltf.Asset(f).json, joint) for f in sorted(glob.glob(os.path.join(examples, "*.glb")))),
               key=lambda q: quat_angle(q, rest))
    node = next(i for i, n in enumerate(doc["nodes"]) if "TSK_torque_skinning" in n.get("extensions", {}))
    joint_node = next(i for i, n in enumerate(doc["nodes"]) if n.get("name") == joint)
    ext = doc["nodes"][node]["extensions"]["TSK_torque_skinning"]
    # Layout version 1: the one `torque`; version 2: every channel of `torques`, all driven alike.
    base = f"/nodes/{node}/extensions/TSK_torque_skinning"
    channels = ([(f"{base}/torque/value", ext["torque"])] if "torque" in ext else
                [(f"{base}/torques/{k}/value", c) for k, c in enumerate(ext["torques"])])

    data = bytearray(asset.buffers[0][: doc["buffers"][0]["byteLength"]])

    def accessor(values, kind):
        while len(data) % 4:
            data.append(0)
        offset = len(data)
        data.extend(struct.pack(f"<{len(values)}f", *values))
        doc.setdefault("bufferViews", []).append({"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(values)})
        n = len(values) // tsk_gltf.TYPE_COMPONENTS[kind]
        acc = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": n, "type": kind}
        if kind == "SCALAR" and n:
            acc["min"], acc["max"] = [min(values)], [max(values)]
        doc.setdefault("accessors", []).append(acc)
        return len(doc["accessors"]) - 1

    keys = accessor([0.0, 1.5, 3.0], "SCALAR")
    rotations = accessor(rest + bent + rest, "VEC4")
    hold_keys = accessor([0.0, 1.0, 2.0], "SCALAR")
    ptr = lambda s, p: {"sampler": s, "target": {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": p}}}}
    curl = {"name": "curl", "samplers": [{"input": keys, "output": rotations, "interpolation": "LINEAR"}],
            "channels": [{"sampler": 0, "target": {"node": joint_node, "path": "rotation"}}]}
    hold = {"name": "hold", "samplers": [], "channels": []}
    for pointer, c in channels:
        lo, hi = c["min"], c["max"]
        curl["samplers"].append({"input": keys, "output": accessor([lo, hi, lo], "SCALAR"), "interpolation": "LINEAR"})
        curl["channels"].append(ptr(len(curl["samplers"]) - 1, pointer))
        hold["samplers"].append({"input": hold_keys, "output": accessor([lo, hi, hi], "SCALAR"), "interpolation": "STEP"})
        hold["channels"].append(ptr(len(hold["samplers"]) - 1, pointer))
    doc["animations"] = [curl, hold]
    used = doc.setdefault("extensionsUsed", [])
    if "KHR_animation_pointer" not in used:
        used.append("KHR_animation_pointer")
    while len(data) % 4:
        data.append(0)
    doc["buffers"][0]["byteLength"] = len(data)
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    total = 12 + 8 + len(text) + 8 + len(data)
    with open(out, "wb") as f:
        f.write(struct.pack("<III", tsk_gltf.GLB_MAGIC, 2, total))
        f.write(struct.pack("<II", len(text), tsk_gltf.CHUNK_JSON) + text)
        f.write(struct.pack("<II", len(data), tsk_gltf.CHUNK_BIN) + bytes(data))


if __name__ == "__main__":
    main()
