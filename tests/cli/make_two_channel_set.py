"""A small two-channel fit set (layout version 2) from the arm sample, for the pipeline tests.

  python3 make_two_channel_set.py ARM_SAMPLE_DIR OUT_DIR

The arm's 30 examples keep their poses, shapes and elbow torques (0..40 N*m); a second channel on
the shoulder (0..20 N*m) adds a bump on the top of the upper arm: each vertex moves along its posed
normal by (tau_s / 20) * h * exp(-d^2 / r^2), d its bind distance to a centre near the shoulder
(h = 2 %, r = 20 % of the mesh's length). The shoulder torques cycle 0, 10, 20 independently of the
elbow's, so the fit can separate the channels. Writes OUT_DIR/rig.glb (a copy), OUT_DIR/examples/*.glb
(each example with its POSITION and bounds replaced) and OUT_DIR/manifest.json.
"""

import json
import math
import os
import shutil
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import CHUNK_BIN, CHUNK_JSON, GLB_MAGIC, Asset, read_container  # noqa: E402


def mesh_triangles_and_positions(asset):
    prim = asset.json["meshes"][0]["primitives"][0]
    flat = asset.read(prim["attributes"]["POSITION"])
    pos = [flat[i:i + 3] for i in range(0, len(flat), 3)]
    return prim, asset.read(prim["indices"]), pos


def normals(pos, idx):
    n = [[0.0, 0.0, 0.0] for _ in pos]
    for t in range(0, len(idx), 3):
        a, b, c = (pos[i] for i in idx[t:t + 3])
        u = [b[k] - a[k] for k in range(3)]
        v = [c[k] - a[k] for k in range(3)]
        cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        for i in idx[t:t + 3]:
            for k in range(3):
                n[i][k] += cr[k]
    out = []
    for x in n:
        length = math.sqrt(sum(c * c for c in x)) or 1.0
        out.append([c / length for c in x])
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1:]
    manifest = json.load(open(os.path.join(src, "manifest.json")))
    os.makedirs(os.path.join(out, "examples"), exist_ok=True)
    shutil.copyfile(os.path.join(src, manifest["rig"]), os.path.join(out, "rig.glb"))

    _, _, bind = mesh_triangles_and_positions(Asset(os.path.join(src, manifest["rig"])))
    lo = [min(p[k] for p in bind) for k in range(3)]
    hi = [max(p[k] for p in bind) for k in range(3)]
    length = max(hi[k] - lo[k] for k in range(3))
    axis = max(range(3), key=lambda k: hi[k] - lo[k])
    centre = [(lo[k] + hi[k]) / 2 for k in range(3)]
    centre[axis] = lo[axis] + 0.15 * (hi[axis] - lo[axis])
    up = 1 if axis != 1 else 2
    centre[up] = hi[up]
    r, h = 0.2 * length, 0.02 * length
    weight = [math.exp(-sum((p[k] - centre[k]) ** 2 for k in range(3)) / (r * r)) for p in bind]

    examples = []
    for i, e in enumerate(manifest["examples"]):
        tau_s = 10.0 * ((i * 2 + i // 5) % 3)
        asset = Asset(os.path.join(src, e["file"]))
        prim, idx, pos = mesh_triangles_and_positions(asset)
        nrm = normals(pos, idx)
        g = tau_s / 20.0
        moved = [[p[k] + g * h * w * n[k] for k in range(3)] for p, n, w in zip(pos, nrm, weight)]
        gltf, blob, _ = read_container(asset.path)
        blob = bytearray(blob)
        acc = gltf["accessors"][prim["attributes"]["POSITION"]]
        view = gltf["bufferViews"][acc["bufferView"]]
        if view.get("byteStride", 12) != 12:
            sys.exit(f"{asset.path}: interleaved POSITION not supported here")
        base = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        flat = [c for p in moved for c in p]
        struct.pack_into(f"<{len(flat)}f", blob, base, *flat)
        stored = struct.unpack_from(f"<{len(flat)}f", blob, base)
        acc["min"] = [min(stored[k::3]) for k in range(3)]
        acc["max"] = [max(stored[k::3]) for k in range(3)]
        js = json.dumps(gltf, separators=(",", ":")).encode()
        js += b" " * ((4 - len(js) % 4) % 4)
        name = f"examples/{i:03d}.glb"
        with open(os.path.join(out, name), "wb") as f:
            f.write(struct.pack("<III", GLB_MAGIC, 2, 12 + 8 + len(js) + 8 + len(blob)))
            f.write(struct.pack("<II", len(js), CHUNK_JSON) + js)
            f.write(struct.pack("<II", len(blob), CHUNK_BIN) + bytes(blob))
        examples.append({"file": name, "torque": {"elbow": e["torque"], "shoulder": tau_s}})
    m = {"rig": "rig.glb", "torques": [dict(manifest["torque"]), {"joint": "shoulder", "min": 0, "max": 20, "unit": "N*m"}],
         "examples": examples}
    if "mesh" in manifest:
        m["mesh"] = manifest["mesh"]
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(m, f, indent=1)


if __name__ == "__main__":
    main()
