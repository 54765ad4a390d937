"""Adds torque tracks to a fitted asset, as the shared contract of issue 17 defines them, for the
pipeline tests (until `torqueskin torque` writes them itself, and independent of it after).

  python3 make_torque_track.py FITTED.glb OUT.glb [--lead-node] [--value]

For the node carrying TSK_torque_skinning (layout version 1 or 2) it appends three clips, each with
a rotation channel on the (first) torque joint and one KHR_animation_pointer channel per torque
channel, `/nodes/N/extensions/TSK_torque_skinning/torque/value` (v1) or `.../torques/K/value` (v2):
  - "curl"  LINEAR, 7 keys over 3 s; keys 2 and 4 lie on their neighbours' line (so that
            `gltf-transform resample` removes them: the test checks the values survive that);
  - "hold"  STEP, 5 keys, the middle one between equal neighbours (resample removes it);
  - "swing" CUBICSPLINE, 4 keys with in/out tangents;
  - "creep" LINEAR, 4 keys, key 2 off its neighbours' line by 2e-6 of the range: within resample's
            absolute tolerance (1e-4) for ranges up to 50, beyond the 1e-6 of the range the plugin
            allows, so the plugin must keep the original keys.
The values stay within each channel's [min, max]. Adds KHR_animation_pointer to extensionsUsed.
--lead-node: first prepends a node in no scene (every node index shifts by one), which
`gltf-transform prune` removes: the pointers' node index must follow.
--value: sets each channel's `value` (the contract's current torque) to its mid range.
The GLB's single buffer grows; nothing else changes. Written to a temporary file, then renamed.
"""

import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import CHUNK_BIN, CHUNK_JSON, GLB_MAGIC, read_container, tsk_extensions  # noqa: E402

PREFIX = "/extensions/TSK_torque_skinning/"


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def quat_mul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz]


def prepend_node(gltf):
    """Inserts an empty node at index 0 and renumbers every node index of the asset (scenes, children,
    skins, animation targets, the extension's joints and frame nodes)."""
    up = lambda i: i + 1 if isinstance(i, int) and i >= 0 else i  # noqa: E731 (-1: the identity frame)
    for scene in gltf.get("scenes", []):
        scene["nodes"] = [up(i) for i in scene.get("nodes", [])]
    for node in gltf.get("nodes", []):
        if "children" in node:
            node["children"] = [up(i) for i in node["children"]]
    for skin in gltf.get("skins", []):
        skin["joints"] = [up(i) for i in skin["joints"]]
        if "skeleton" in skin:
            skin["skeleton"] = up(skin["skeleton"])
    for anim in gltf.get("animations", []):
        for ch in anim.get("channels", []):
            if "node" in ch.get("target", {}):
                ch["target"]["node"] = up(ch["target"]["node"])
    for _, ext in tsk_extensions(gltf):
        for ch in ([ext["torque"]] if "torque" in ext else []) + ext.get("torques", []):
            ch["joint"] = up(ch["joint"])
        ext["features"]["joints"] = [up(i) for i in ext["features"]["joints"]]
        frames = ext.get("predictors", {}).get("frames")
        if frames:
            frames["nodes"] = [up(i) for i in frames["nodes"]]
    gltf["nodes"].insert(0, {"name": "unused_lead_node"})


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    flags = set(a for a in sys.argv[1:] if a.startswith("--"))
    if len(args) != 2 or not flags <= {"--lead-node", "--value"}:
        sys.exit(__doc__)
    src, out = args
    gltf, bin_bytes, _ = read_container(src)
    if "--lead-node" in flags:
        prepend_node(gltf)
    if bin_bytes is None or len(gltf.get("buffers", [])) != 1:
        sys.exit(f"{src}: expected a GLB with one buffer")
    carriers = tsk_extensions(gltf)
    if len(carriers) != 1:
        sys.exit(f"{src}: {len(carriers)} nodes carry TSK_torque_skinning, expected 1")
    node, ext = carriers[0]
    channels = [ext["torque"]] if ext["version"] == 1 else ext["torques"]
    if "--value" in flags:
        for ch in channels:
            ch["value"] = f32((ch["min"] + ch["max"]) / 2)
    suffixes = ["torque/value"] if ext["version"] == 1 else [f"torques/{k}/value" for k in range(len(channels))]
    joint = channels[0]["joint"]
    rest = gltf["nodes"][joint].get("rotation", [0, 0, 0, 1])

    blob = bytearray(bin_bytes)
    views = gltf.setdefault("bufferViews", [])
    accessors = gltf.setdefault("accessors", [])

    def add_accessor(values, kind, minmax=False):
        while len(blob) % 4:
            blob.append(0)
        offset = len(blob)
        blob.extend(struct.pack(f"<{len(values)}f", *values))
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(values)})
        width = {"SCALAR": 1, "VEC4": 4}[kind]
        acc = {"bufferView": len(views) - 1, "componentType": 5126, "count": len(values) // width, "type": kind}
        if minmax:
            acc["min"] = [min(map(f32, values))]
            acc["max"] = [max(map(f32, values))]
        accessors.append(acc)
        return len(accessors) - 1

    def rotation_keys(times, angles_deg):
        values = []
        for a in angles_deg:
            h = math.radians(a) / 2
            values.extend(quat_mul(rest, [math.sin(h), 0.0, 0.0, math.cos(h)]))
        return values

    clips = {
        # name: (interpolation, times, fractions of each channel's range per key)
        "curl": ("LINEAR", [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0], [0.0, 0.25, 0.5, 0.9, 0.6, 0.3, 0.0]),
        "hold": ("STEP", [0.0, 0.75, 1.5, 2.25, 3.0], [0.2, 0.7, 0.7, 0.7, 0.1]),
        "swing": ("CUBICSPLINE", [0.0, 1.0, 2.0, 3.0], [0.1, 0.8, 0.4, 0.6]),
        "creep": ("LINEAR", [0.0, 1.0, 2.0, 3.0], [0.1, 0.3, 0.5 + 2e-6, 0.7]),
    }
    animations = gltf.setdefault("animations", [])
    for name, (interp, times, fractions) in clips.items():
        samplers, chans = [], []
        t_acc = add_accessor(times, "SCALAR", minmax=True)
        rot = rotation_keys(times, [60 * f for f in fractions])
        if interp == "CUBICSPLINE":
            rot = [x for i in range(len(times)) for x in [0.0] * 4 + rot[4 * i:4 * i + 4] + [0.0] * 4]
        samplers.append({"input": t_acc, "output": add_accessor(rot, "VEC4"), "interpolation": interp})
        chans.append({"sampler": 0, "target": {"node": joint, "path": "rotation"}})
        for k, (ch, suffix) in enumerate(zip(channels, suffixes)):
            lo, hi = ch["min"], ch["max"]
            # Each channel its own shape: shift the fractions by k (wrapping within [0, 1]).
            vals = [lo + (hi - lo) * (f + 0.15 * k if f + 0.15 * k <= 1.0 else f + 0.15 * k - 1.0) for f in fractions]
            if interp == "CUBICSPLINE":
                # tangents in units per second; kept small so the curve stays inside [min, max]
                vals = [x for v in vals for x in (0.1 * (hi - lo), v, -0.1 * (hi - lo))]
            samplers.append({"input": t_acc, "output": add_accessor(vals, "SCALAR"), "interpolation": interp})
            chans.append({"sampler": len(samplers) - 1,
                          "target": {"path": "pointer",
                                     "extensions": {"KHR_animation_pointer": {"pointer": f"/nodes/{node}{PREFIX}{suffix}"}}}})
        animations.append({"name": name, "samplers": samplers, "channels": chans})
    used = gltf.setdefault("extensionsUsed", [])
    if "KHR_animation_pointer" not in used:
        used.append("KHR_animation_pointer")
    while len(blob) % 4:
        blob.append(0)
    gltf["buffers"][0]["byteLength"] = len(blob)

    js = json.dumps(gltf, separators=(",", ":")).encode("utf-8")
    js += b" " * ((4 - len(js) % 4) % 4)
    total = 12 + 8 + len(js) + 8 + len(blob)
    tmp = out + ".tmp"
    with open(tmp, "wb") as f:
        f.write(struct.pack("<III", GLB_MAGIC, 2, total))
        f.write(struct.pack("<II", len(js), CHUNK_JSON) + js)
        f.write(struct.pack("<II", len(blob), CHUNK_BIN) + bytes(blob))
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
