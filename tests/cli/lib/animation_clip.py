"""Adds animation clips to a fitted asset and computes, independently of torqueskin, what a clip
samples to: the pose file and torque that `torqueskin pose --pose P --torque T` must turn into the same
bytes as `pose --animation CLIP --time t` (tests/cli/pose_animation.sh).

  animation_clip.py add FITTED.glb OUT.glb          clips "linear", "step", "cubic" on the torque joint
  animation_clip.py sample OUT.glb CLIP TIME POSE.gltf   writes the pose at TIME, prints the torque
  animation_clip.py bad OUT.glb CASE BAD.glb        one broken clip (CASE: pointer_channel, torque_range, weights, step_zero)
  animation_clip.py strip FITTED.glb OUT.glb        the asset without its clips (the arm sample carries curl_10kg)

The sampling follows the glTF 2.0 spec (Appendix C) in double precision from the float32 keys, in the
operation order the spec's formulas give, so that a correct implementation agrees to the last bit.
Standard library only.
"""

import json
import math
import struct
import sys

EXT = "TSK_torque_skinning"


def read_glb(path):
    data = open(path, "rb").read()
    jl = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jl])
    bl = struct.unpack_from("<I", data, 20 + jl)[0]
    return doc, bytearray(data[28 + jl:28 + jl + bl])


def write_glb(path, doc, bin_):
    j = json.dumps(doc, separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    bin_ = bytes(bin_) + b"\0" * (-len(bin_) % 4)
    total = 12 + 8 + len(j) + 8 + len(bin_)
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, total))
        f.write(struct.pack("<I4s", len(j), b"JSON") + j)
        f.write(struct.pack("<I4s", len(bin_), b"BIN\0") + bin_)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def add_floats(doc, bin_, values, type_):
    while len(bin_) % 4:
        bin_.append(0)
    offset = len(bin_)
    bin_ += struct.pack("<%df" % len(values), *values)
    doc["buffers"][0]["byteLength"] = len(bin_)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(values)})
    n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[type_]
    acc = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": len(values) // n, "type": type_}
    if type_ == "SCALAR":
        acc["min"], acc["max"] = [min(values)], [max(values)]
    doc["accessors"].append(acc)
    return len(doc["accessors"]) - 1


def ext_node(doc):
    for i, n in enumerate(doc["nodes"]):
        if EXT in n.get("extensions", {}):
            return i
    raise SystemExit("no node carries " + EXT)


def qmul(a, b):  # (x, y, z, w)
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz]


TIMES = [0.0, 1.0, 2.0]
ANGLES = [0.0, 60.0, 120.0]  # elbow flexion, degrees
TORQUES = [0.0, 30.0, 10.0]


def add(src, out):
    doc, bin_ = read_glb(src)
    e = ext_node(doc)
    joint = doc["nodes"][e]["extensions"][EXT]["torque"]["joint"]
    rest = doc["nodes"][joint].get("rotation", [0, 0, 0, 1])
    keys = []
    for a in ANGLES:
        h = math.radians(a) / 2
        keys += qmul(rest, [0.0, 0.0, math.sin(h), math.cos(h)])
    pointer = "/nodes/%d/extensions/%s/torque/value" % (e, EXT)
    t = add_floats(doc, bin_, TIMES, "SCALAR")
    animations = []
    for mode in ("LINEAR", "STEP", "CUBICSPLINE"):
        if mode == "CUBICSPLINE":  # per key: in-tangent, value, out-tangent
            rot, tq = [], []
            tangents = [[0.1, -0.2, 0.3, 0.05], [0.2, 0.1, -0.1, 0.0], [-0.3, 0.0, 0.2, 0.1]]
            for k in range(3):
                rot += [c * 0.5 for c in tangents[k]] + keys[4 * k:4 * k + 4] + tangents[k]
                tq += [-5.0 * (k + 1), TORQUES[k], 7.0 * (k + 1)]
        else:
            rot, tq = keys, TORQUES
        r = add_floats(doc, bin_, rot, "VEC4")
        q = add_floats(doc, bin_, tq, "SCALAR")
        animations.append({
            "name": {"LINEAR": "linear", "STEP": "step", "CUBICSPLINE": "cubic"}[mode],
            "samplers": [{"input": t, "output": r, "interpolation": mode}, {"input": t, "output": q, "interpolation": mode}],
            "channels": [{"sampler": 0, "target": {"node": joint, "path": "rotation"}},
                         {"sampler": 1, "target": {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": pointer}}}}],
        })
    doc["animations"] = animations
    used = doc.setdefault("extensionsUsed", [])
    if "KHR_animation_pointer" not in used:
        used.append("KHR_animation_pointer")
    write_glb(out, doc, bin_)


def read_floats(doc, bin_, accessor):
    a = doc["accessors"][accessor]
    v = doc["bufferViews"][a["bufferView"]]
    n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]] * a["count"]
    return list(struct.unpack_from("<%df" % n, bin_, v.get("byteOffset", 0) + a.get("byteOffset", 0)))


def normalize(q):
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return [c / n for c in q]


def slerp(a, b, s):
    dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    if dot < 0:
        b = [-c for c in b]
        dot = -dot
    wa, wb = 1.0 - s, s
    if dot < 1.0 - 1e-9:
        angle = math.acos(min(dot, 1.0))
        sa = math.sin(angle)
        wa = math.sin((1.0 - s) * angle) / sa
        wb = math.sin(s * angle) / sa
    return normalize([wa * a[c] + wb * b[c] for c in range(4)])


def sample_track(times, values, nc, mode, quat, t):
    cubic = mode == "CUBICSPLINE"

    def key(k):
        base = (3 * k + 1) * nc if cubic else k * nc
        return values[base:base + nc]

    def fix(v):
        return normalize(v) if quat else v

    n = len(times)
    if n == 1 or t <= times[0]:
        return fix(key(0))
    if t >= times[-1]:
        return fix(key(n - 1))
    k = max(i for i in range(n) if times[i] <= t)
    dt = times[k + 1] - times[k]
    s = (t - times[k]) / dt
    if mode == "STEP":
        return fix(key(k))
    if mode == "LINEAR":
        if quat:
            return slerp(key(k), key(k + 1), s)
        return [(1.0 - s) * key(k)[c] + s * key(k + 1)[c] for c in range(nc)]
    p0, p1 = key(k), key(k + 1)
    b0 = values[(3 * k + 2) * nc:(3 * k + 3) * nc]
    a1 = values[(3 * (k + 1)) * nc:(3 * (k + 1) + 1) * nc]
    s2 = s * s
    s3 = s2 * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    out = [h00 * p0[c] + h10 * dt * b0[c] + h01 * p1[c] + h11 * dt * a1[c] for c in range(nc)]
    return fix(out)


def sample(path, clip, time, pose_out):
    doc, bin_ = read_glb(path)
    anim = next(a for a in doc["animations"] if a["name"] == clip)
    start = min(min(read_floats(doc, bin_, s["input"])) for s in anim["samplers"])
    end = max(max(read_floats(doc, bin_, s["input"])) for s in anim["samplers"])
    t = min(max(float(time), start), end)
    nodes = [{k: v for k, v in n.items() if k in ("name", "translation", "rotation", "scale", "children")} for n in doc["nodes"]]
    torque = None
    for ch in anim["channels"]:
        s = anim["samplers"][ch["sampler"]]
        times, values = read_floats(doc, bin_, s["input"]), read_floats(doc, bin_, s["output"])
        mode = s.get("interpolation", "LINEAR")
        target = ch["target"]
        if target["path"] == "pointer":
            torque = sample_track(times, values, 1, mode, False, t)[0]
        else:
            nc = 4 if target["path"] == "rotation" else 3
            nodes[target["node"]][target["path"]] = sample_track(times, values, nc, mode, target["path"] == "rotation", t)
    json.dump({"asset": {"version": "2.0"}, "nodes": nodes, "scenes": [{"nodes": [0]}], "scene": 0}, open(pose_out, "w"))
    print(repr(torque))


def bad(path, case, out):
    doc, bin_ = read_glb(path)
    e = ext_node(doc)
    anim = doc["animations"][0]
    if case == "pointer_channel":  # a channel index the one-channel model lacks
        anim["channels"][1]["target"]["extensions"]["KHR_animation_pointer"]["pointer"] = "/nodes/%d/extensions/%s/torques/1/value" % (e, EXT)
    elif case == "torque_range":  # a key above the channel's max
        q = add_floats(doc, bin_, [0.0, 30.0, 1e4], "SCALAR")
        anim["samplers"][1]["output"] = q
    elif case == "weights":  # the fitted mesh's morph weights animated
        w = add_floats(doc, bin_, [0.0, 1.0, 0.0], "SCALAR")
        anim["samplers"].append({"input": anim["samplers"][0]["input"], "output": w})
        anim["channels"].append({"sampler": len(anim["samplers"]) - 1, "target": {"node": e, "path": "weights"}})
    elif case == "torque_output":  # torque keys as a VEC3
        q = add_floats(doc, bin_, [0.0] * 9, "VEC3")
        anim["samplers"][1]["output"] = q
    else:
        raise SystemExit("unknown case " + case)
    write_glb(out, doc, bin_)


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "add":
        add(sys.argv[2], sys.argv[3])
    elif cmd == "sample":
        sample(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5])
    elif cmd == "bad":
        bad(sys.argv[2], sys.argv[3], sys.argv[4])
    elif cmd == "strip":
        doc, bin_ = read_glb(sys.argv[2])
        doc.pop("animations", None)
        write_glb(sys.argv[3], doc, bin_)
    else:
        raise SystemExit(__doc__)
