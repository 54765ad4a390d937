"""Samples a clip of an asset at one time, independently of torqueskin, for the round-trip test.

  python3 sample_clip_pose.py ASSET.glb CLIP T POSE.gltf

Writes POSE.gltf, the asset's nodes (names, hierarchy) with the local transforms the clip's
translation / rotation / scale channels give at time T (glTF interpolation: STEP, LINEAR with
shortest-path slerp for rotations, CUBICSPLINE Hermite; rotations normalised; T clamped to the
clip's keys; nodes the clip does not animate keep their stored transform), for `torqueskin pose
--pose`. Prints the torque argument the clip's KHR_animation_pointer channels give at T for
`torqueskin pose --torque`: the value (layout version 1) or JOINT=VALUE,... (version 2, joints by
node name; a channel the clip does not animate at its `value`, default its minimum), full precision. Exit 1 when the clip does not exist or has no torque channel.
"""

import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import Asset, tsk_extensions  # noqa: E402

POINTER = re.compile(r"^/nodes/(\d+)/extensions/TSK_torque_skinning/(torque/value|torques/(\d+)/value)$")


def sample(times, values, width, interp, t, rotation):
    n = len(times)
    cubic = interp == "CUBICSPLINE"

    def key(i, part=1):  # part: 0 in-tangent, 1 value, 2 out-tangent (CUBICSPLINE)
        base = (3 * i + part) * width if cubic else i * width
        return values[base:base + width]

    if t <= times[0]:
        out = key(0)
    elif t >= times[-1]:
        out = key(n - 1)
    else:
        i = max(j for j in range(n) if times[j] <= t)
        dt = times[i + 1] - times[i]
        s = (t - times[i]) / dt
        a, b = key(i), key(i + 1)
        if interp == "STEP":
            out = a
        elif cubic:
            s2, s3 = s * s, s * s * s
            m0, m1 = key(i, 2), key(i + 1, 0)
            out = [(2 * s3 - 3 * s2 + 1) * a[k] + (s3 - 2 * s2 + s) * dt * m0[k] + (-2 * s3 + 3 * s2) * b[k] + (s3 - s2) * dt * m1[k]
                   for k in range(width)]
        elif rotation:
            d = sum(x * y for x, y in zip(a, b))
            if d < 0:
                b, d = [-x for x in b], -d
            if d > 0.9995:
                out = [x + s * (y - x) for x, y in zip(a, b)]
            else:
                th = math.acos(min(1.0, d))
                wa, wb = math.sin((1 - s) * th) / math.sin(th), math.sin(s * th) / math.sin(th)
                out = [wa * x + wb * y for x, y in zip(a, b)]
        else:
            out = [x + s * (y - x) for x, y in zip(a, b)]
    out = list(out)
    if rotation:
        norm = math.sqrt(sum(x * x for x in out))
        out = [x / norm for x in out]
    return out


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    path, clip, t, out_path = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    asset = Asset(path)
    j = asset.json
    anims = [a for a in j.get("animations", []) if a.get("name") == clip]
    if len(anims) != 1:
        sys.exit(f"{path}: {len(anims)} clips named {clip!r}")
    anim = anims[0]
    nodes = [{k: v for k, v in n.items() if k in ("name", "children", "translation", "rotation", "scale", "matrix")} for n in j["nodes"]]
    carriers = dict(tsk_extensions(j))
    torques = {}
    for ch in anim["channels"]:
        sampler = anim["samplers"][ch["sampler"]]
        interp = sampler.get("interpolation", "LINEAR")
        times, values = asset.read(sampler["input"]), asset.read(sampler["output"])
        target = ch["target"]
        if target["path"] == "pointer":
            m = POINTER.match(target.get("extensions", {}).get("KHR_animation_pointer", {}).get("pointer", ""))
            if not m or int(m.group(1)) not in carriers:
                sys.exit(f"{path}: clip {clip!r}: a pointer channel that is not a torque value of the extension's node")
            torques[m.group(2)] = sample(times, values, 1, interp, t, False)[0]
            continue
        width = {"translation": 3, "rotation": 4, "scale": 3}.get(target["path"])
        if width is None:
            continue  # weights: not part of a pose
        node = nodes[target["node"]]
        if "matrix" in node:
            sys.exit(f"{path}: node {target['node']} has a matrix and is animated")
        node[target["path"]] = sample(times, values, width, interp, t, target["path"] == "rotation")
    if not torques:
        sys.exit(f"{path}: clip {clip!r} has no torque channel")
    children = {c for n in nodes for c in n.get("children", [])}
    pose = {"asset": {"version": "2.0", "generator": "tests/cli/sample_clip_pose.py"}, "nodes": nodes,
            "scenes": [{"nodes": [i for i in range(len(nodes)) if i not in children]}], "scene": 0}
    tmp = out_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(pose, f)
    os.replace(tmp, out_path)
    ext = next(iter(carriers.values()))
    if ext["version"] == 1:
        print(repr(torques["torque/value"]))
    else:
        names = [j["nodes"][c["joint"]].get("name", str(c["joint"])) for c in ext["torques"]]
        # a channel the clip does not animate keeps its `value` (default: its minimum)
        vals = [torques.get(f"torques/{k}/value", c.get("value", c["min"])) for k, c in enumerate(ext["torques"])]
        print(",".join(f"{n}={v!r}" for n, v in zip(names, vals)))


if __name__ == "__main__":
    main()
