# Checks for tests/cli/blender_roundtrip.sh, plain Python (no numpy):
#   blender_compare.py posed A.glb B.glb TOLERANCE
#       both are `torqueskin pose` outputs: same vertex count, every POSITION within TOLERANCE x the
#       bounding-box diagonal of A's; prints the largest deviation
#   blender_compare.py same-model ORIGINAL.glb EXPORTED.glb
#       EXPORTED carries TSK_torque_skinning (in extensionsUsed, not required) on a node with mesh and
#       skin, and it is ORIGINAL's: the same JSON values, node references naming the same nodes (by name),
#       the skin reference the node's skin, and every referenced accessor holding the same
#       componentType, type, count and bytes
#   blender_compare.py no-extension FILE.glb
#       FILE has no TSK_torque_skinning anywhere
# Exit status 0 when the check holds, 1 otherwise (with a message).
import json
import math
import struct
import sys

EXT = "TSK_torque_skinning"
SIZE = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
# The references of layout version 1 (schemas/README.md): accessor-valued and node-valued properties.
ACCESSORS = {"weldMap", "representatives", "restPositions", "triangles", "freeVertices", "activeTriangles", "areas",
             "incidenceOffsets", "incidenceTriangles", "incidenceCorners", "permutation", "columnPointers",
             "rowIndices", "values", "restFrameInverses", "min", "max", "triangleFrames"}
NODES = {("torque", "joint"), ("features", "joints"), ("frames", "nodes")}
# Layout version 2: each torques[k] names its joint and holds two accessors.
CHANNEL_ACCESSORS = {"triangles", "predictors"}


def load(path):
    b = open(path, "rb").read()
    if path.endswith(".gltf"):  # one external buffer, as Blender's "glTF Separate" writes
        import os
        j = json.loads(b)
        uri = j["buffers"][0]["uri"] if j.get("buffers") else None
        binary = open(os.path.join(os.path.dirname(path), uri), "rb").read() if uri else b""
        return j, binary
    if b[:4] != b"glTF":
        raise SystemExit(f"FAIL: {path} is not a GLB")
    n = struct.unpack_from("<I", b, 12)[0]
    j = json.loads(b[20:20 + n])
    binary = b""
    if len(b) > 20 + n + 8:
        m = struct.unpack_from("<I", b, 20 + n)[0]
        binary = b[28 + n:28 + n + m]
    return j, binary


def accessor_bytes(j, binary, i):
    a = j["accessors"][i]
    bv = j["bufferViews"][a["bufferView"]]
    size = SIZE[a["componentType"]] * COMPONENTS[a["type"]]
    start = bv.get("byteOffset", 0) + a.get("byteOffset", 0)
    if bv.get("byteStride", size) != size:
        raise SystemExit(f"FAIL: accessor {i} is strided")
    return a["componentType"], a["type"], a["count"], binary[start:start + a["count"] * size]


def positions(path):
    j, binary = load(path)
    out = []
    for prim in j["meshes"][0]["primitives"]:
        ct, t, count, data = accessor_bytes(j, binary, prim["attributes"]["POSITION"])
        assert ct == 5126 and t == "VEC3"
        v = struct.unpack(f"<{3 * count}f", data)
        out += [v[3 * k:3 * k + 3] for k in range(count)]
    return out


def posed(a_path, b_path, tolerance):
    a, b = positions(a_path), positions(b_path)
    if len(a) != len(b):
        print(f"FAIL: {a_path} has {len(a)} vertices, {b_path} {len(b)}")
        return 1
    lo = [min(p[c] for p in a) for c in range(3)]
    hi = [max(p[c] for p in a) for c in range(3)]
    diag = math.dist(lo, hi)
    worst, at = 0.0, 0
    for k, (p, q) in enumerate(zip(a, b)):
        d = math.dist(p, q)
        if d > worst:
            worst, at = d, k
    rel = worst / diag if diag > 0 else worst
    verdict = "ok  " if rel <= tolerance else "FAIL:"
    print(f"{verdict} posed positions of {b_path} vs {a_path}: {len(a)} vertices, largest deviation {worst:.3g} "
          f"(vertex {at}) = {rel:.3g} of the bbox diagonal {diag:.4g} (tolerance {tolerance:g})")
    return 0 if rel <= tolerance else 1


def carrier(j, path):
    found = [(i, n) for i, n in enumerate(j.get("nodes", [])) if EXT in (n.get("extensions") or {})]
    if len(found) != 1:
        raise SystemExit(f"FAIL: {path} has {len(found)} nodes with {EXT}, expected 1")
    return found[0]


def same_model(orig_path, exp_path):
    jo, bo = load(orig_path)
    je, be = load(exp_path)
    problems = []
    if EXT not in je.get("extensionsUsed", []):
        problems.append("not in extensionsUsed")
    if EXT in je.get("extensionsRequired", []):
        problems.append("listed in extensionsRequired")
    io, no = carrier(jo, orig_path)
    ie, ne = carrier(je, exp_path)
    if "mesh" not in ne or "skin" not in ne:
        problems.append("the carrying node has no mesh or no skin")
    counted = [0]

    def node_name(j, i):
        return None if i == -1 else j["nodes"][i].get("name")

    def walk(a, b, path):
        if isinstance(a, dict):
            if not isinstance(b, dict) or set(a) != set(b):
                problems.append(f"{path}: keys {sorted(a) if isinstance(a, dict) else a} vs {sorted(b) if isinstance(b, dict) else b}")
                return
            for k in a:
                walk(a[k], b[k], path + (k,))
            return
        if isinstance(a, list) and a and isinstance(a[0], dict):  # torques (layout version 2)
            if not isinstance(b, list) or len(a) != len(b):
                problems.append(f"{'/'.join(path)}: {len(a)} entries -> {len(b) if isinstance(b, list) else b!r}")
                return
            for k, (x, y) in enumerate(zip(a, b)):
                walk(x, y, path + (str(k),))
            return
        key = path[-1]
        channel = path[0] == "torques"
        if path == ("skin",):
            if a != no.get("skin") or b != ne.get("skin"):
                problems.append(f"skin reference {a} -> {b} is not the node's skin")
        elif path[-2:] in NODES or (channel and key == "joint"):
            la = a if isinstance(a, list) else [a]
            lb = b if isinstance(b, list) else [b]
            na = [node_name(jo, i) for i in la]
            nb = [node_name(je, i) for i in lb]
            if na != nb:
                problems.append(f"{'/'.join(path)}: names {na} -> {nb}")
        elif (key in ACCESSORS and path[0] in ("surface", "poisson", "predictors")) or (channel and key in CHANNEL_ACCESSORS):
            xa, xb = accessor_bytes(jo, bo, a), accessor_bytes(je, be, b)
            counted[0] += 1
            if xa != xb:
                problems.append(f"{'/'.join(path)}: accessor {a} -> {b} differs "
                                f"({xa[:3]} vs {xb[:3]}, bytes {'equal' if xa[3] == xb[3] else 'differ'})")
            acc = je["accessors"][b]
            if acc.get("normalized") or "sparse" in acc or "byteStride" in je["bufferViews"][acc["bufferView"]] \
                    or "target" in je["bufferViews"][acc["bufferView"]]:
                problems.append(f"{'/'.join(path)}: exported accessor {b} is normalized/sparse/strided/targeted")
        elif a != b:
            problems.append(f"{'/'.join(path)}: {a!r} -> {b!r}")

    walk(no["extensions"][EXT], ne["extensions"][EXT], ())
    for p in problems:
        print(f"FAIL: {exp_path}: {EXT}: {p}")
    if not problems:
        print(f"ok   {exp_path}: {EXT} on node {ie} '{ne.get('name')}' (was node {io}) is {orig_path}'s: "
              f"same values, same referenced node names, {counted[0]} accessors with identical bytes")
    return 1 if problems else 0


def no_extension(path):
    j, _ = load(path)
    text = json.dumps(j)
    if EXT in text:
        print(f"FAIL: {path} still mentions {EXT}")
        return 1
    print(f"ok   {path} has no {EXT} (dropped)")
    return 0


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "posed":
        sys.exit(posed(sys.argv[2], sys.argv[3], float(sys.argv[4])))
    if cmd == "same-model":
        sys.exit(same_model(sys.argv[2], sys.argv[3]))
    if cmd == "no-extension":
        sys.exit(no_extension(sys.argv[2]))
    raise SystemExit(f"unknown command {cmd}")
