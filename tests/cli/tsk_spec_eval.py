#!/usr/bin/env python3
"""Evaluates a TSK_torque_skinning asset by following the "Evaluation" section of schemas/README.md
step by step (plain Python, written from the spec, not from torqueskin's code), and compares the result
with a mesh posed by `torqueskin pose`:

  tsk_spec_eval.py FITTED.glb --pose POSE.glb --torque T --compare POSED.glb [--tolerance 1e-5]

POSE gives the nodes' local transforms (matched by node name, as `torqueskin pose` does). POSED is the
output of `torqueskin pose FITTED --pose POSE --torque T -o POSED`. Passes (exit 0) when every position
agrees within tolerance × the diagonal of the rest shape's bounding box and every normal within
10 × tolerance (absolute). Prints the largest deviations either way.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402

NAME = "TSK_torque_skinning"


# --- small linear algebra (3-vectors as tuples, 3x3 as row lists, 4x4 as row lists) ---------------------
def mat4_identity():
    return [[1.0 if r == c else 0.0 for c in range(4)] for r in range(4)]


def mat4_mul(a, b):
    return [[sum(a[r][i] * b[i][c] for i in range(4)) for c in range(4)] for r in range(4)]


def mat3_mul(a, b):
    return [[sum(a[r][i] * b[i][c] for i in range(3)) for c in range(3)] for r in range(3)]


def mat3_vec(a, v):
    return tuple(sum(a[r][i] * v[i] for i in range(3)) for r in range(3))


def transpose3(a):
    return [[a[c][r] for c in range(3)] for r in range(3)]


def det3(a):
    return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))


def inverse3(a):
    d = det3(a)
    c = [[a[(r + 1) % 3][(k + 1) % 3] * a[(r + 2) % 3][(k + 2) % 3] - a[(r + 1) % 3][(k + 2) % 3] * a[(r + 2) % 3][(k + 1) % 3]
          for k in range(3)] for r in range(3)]
    return [[c[k][r] / d for k in range(3)] for r in range(3)]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def length(a):
    return math.sqrt(sum(x * x for x in a))


def normalize(a):
    """a / |a|, or (0, 0, 1) when a is zero (the spec's convention for normals)."""
    n = length(a)
    return tuple(c / n for c in a) if n > 0 else (0.0, 0.0, 1.0)


def quat_to_mat(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mat_to_quat(m):
    """Unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s)
    elif m[0][0] >= m[1][1] and m[0][0] >= m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = (0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s)
    elif m[1][1] >= m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = ((m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = ((m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s, (m[1][0] - m[0][1]) / s)
    n = length(q)
    return tuple(c / n for c in q)


def rot(m4):
    """The spec's rot(M): proper orthogonal polar factor of the 3x3 part (Higham's iteration)."""
    a = [row[:3] for row in m4[:3]]
    if det3(a) <= 0:
        raise ValueError("rot(): a node transform with a non-positive determinant is not supported by this checker")
    for _ in range(100):
        inv_t = transpose3(inverse3(a))
        nxt = [[0.5 * (a[r][c] + inv_t[r][c]) for c in range(3)] for r in range(3)]
        diff = max(abs(nxt[r][c] - a[r][c]) for r in range(3) for c in range(3))
        a = nxt
        if diff < 1e-15:
            break
    return a


def log_rot(r):
    """Rotation vector (angle in [0, π]) of a rotation matrix."""
    x, y, z, w = mat_to_quat(r)
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    angle = 2.0 * math.atan2(s, w)
    f = angle / s if s > 1e-300 else 2.0
    return (f * x, f * y, f * z)


def exp_quat(r):
    angle = length(r)
    f = math.sin(0.5 * angle) / angle if angle > 1e-300 else 0.5
    return (f * r[0], f * r[1], f * r[2], math.cos(0.5 * angle))


def slerp_shorter(a, b, t):
    if sum(a[i] * b[i] for i in range(4)) < 0:
        b = tuple(-c for c in b)
    dm = math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(4)))
    dp = math.sqrt(sum((a[i] + b[i]) ** 2 for i in range(4)))
    phi = 2.0 * math.atan2(dm, dp)
    sp = math.sin(phi)
    if sp < 1e-9:
        q = tuple((1 - t) * a[i] + t * b[i] for i in range(4))
    else:
        wa, wb = math.sin((1 - t) * phi) / sp, math.sin(t * phi) / sp
        q = tuple(wa * a[i] + wb * b[i] for i in range(4))
    n = length(q)
    return tuple(c / n for c in q)


def sym(s):
    return [[s[0], s[3], s[4]], [s[3], s[1], s[5]], [s[4], s[5], s[2]]]


def frame(p0, p1, p2):
    e1, e2 = sub(p1, p0), sub(p2, p0)
    n = cross(e1, e2)
    s = math.sqrt(length(n))
    n3 = tuple(c / s for c in n) if s > 0 else (0.0, 0.0, 0.0)
    return [[e1[r], e2[r], n3[r]] for r in range(3)]


def clamp01(v):
    return min(1.0, max(0.0, v))


def poly(c, t):
    return sum(ci * t ** d for d, ci in enumerate(c))


# --- glTF -----------------------------------------------------------------------------------------------
def local_matrix(node):
    if "matrix" in node:
        m = node["matrix"]
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    t = node.get("translation", [0.0, 0.0, 0.0])
    q = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    s = node.get("scale", [1.0, 1.0, 1.0])
    n = length(q)
    R = quat_to_mat(tuple(c / n for c in q))
    m = mat4_identity()
    for r in range(3):
        for c in range(3):
            m[r][c] = R[r][c] * s[c]
        m[r][3] = t[r]
    return m


def world_matrices(nodes, local):
    parent = [-1] * len(nodes)
    for i, n in enumerate(nodes):
        for c in n.get("children", []):
            parent[c] = i
    world = [None] * len(nodes)

    def get(i):
        if world[i] is None:
            world[i] = local[i] if parent[i] < 0 else mat4_mul(get(parent[i]), local[i])
        return world[i]

    for i in range(len(nodes)):
        get(i)
    return world


def evaluate(asset, pose_json, torque):
    doc = asset.json
    nodes = doc["nodes"]
    (node_index, ext), = tsk_gltf.tsk_extensions(doc)
    node = nodes[node_index]
    mesh = doc["meshes"][node["mesh"]]
    skin = doc["skins"][ext["skin"]]

    # Local transforms: the rig's stored ones, replaced by the pose's nodes of the same name.
    rest_local = [local_matrix(n) for n in nodes]
    local = list(rest_local)
    by_name = {n.get("name"): i for i, n in enumerate(nodes) if n.get("name")}
    if by_name:
        for pn in pose_json.get("nodes", []):
            if pn.get("name") in by_name:
                local[by_name[pn["name"]]] = local_matrix(pn)
    elif len(pose_json.get("nodes", [])) == len(nodes):
        local = [local_matrix(pn) for pn in pose_json["nodes"]]

    # Step 1.
    world = world_matrices(nodes, local)
    rest_world = world_matrices(nodes, rest_local)
    joints = skin["joints"]
    if "inverseBindMatrices" in skin:
        ibm_flat = asset.read(skin["inverseBindMatrices"])
        ibm = [[[ibm_flat[16 * j + 4 * c + r] for c in range(4)] for r in range(4)] for j in range(len(joints))]
    else:
        ibm = [mat4_identity() for _ in joints]
    M = [mat4_mul(world[joints[i]], ibm[i]) for i in range(len(joints))]
    M0 = [mat4_mul(rest_world[joints[i]], ibm[i]) for i in range(len(joints))]  # at the rest pose ("rest", step 8)

    # glTF vertices: morphed bind positions, normalised influences, and the authored NORMAL (as stored;
    # None for the vertices of a primitive without one).
    weights = node.get("weights", mesh.get("weights", []))
    bind, influences, authored = [], [], []
    for prim in mesh["primitives"]:
        pos = asset.read(prim["attributes"]["POSITION"])
        nv = len(pos) // 3
        if "NORMAL" in prim["attributes"]:
            nrm = asset.read(prim["attributes"]["NORMAL"])
            authored.extend(tuple(nrm[3 * i:3 * i + 3]) for i in range(nv))
        else:
            authored.extend([None] * nv)
        pts = [list(pos[3 * i:3 * i + 3]) for i in range(nv)]
        for t, target in enumerate(prim.get("targets", [])):
            if t < len(weights) and weights[t] != 0 and "POSITION" in target:
                d = asset.read(target["POSITION"])
                for i in range(nv):
                    for c in range(3):
                        pts[i][c] += weights[t] * d[3 * i + c]
        bind.extend(tuple(p) for p in pts)
        sets = []
        k = 0
        while f"JOINTS_{k}" in prim["attributes"]:
            sets.append((asset.read(prim["attributes"][f"JOINTS_{k}"]), asset.read(prim["attributes"][f"WEIGHTS_{k}"])))
            k += 1
        for i in range(nv):
            inf = [(js[4 * i + c], ws[4 * i + c]) for js, ws in sets for c in range(4) if ws[4 * i + c] != 0]
            total = sum(w for _, w in inf)
            influences.append([(j, w / total) for j, w in inf])

    surface, poisson, pred = ext["surface"], ext["poisson"], ext["predictors"]
    W = surface["vertexCount"]
    weld = asset.read(surface["weldMap"])
    reps = asset.read(surface["representatives"])
    rest_flat = asset.read(surface["restPositions"])
    xhat = [tuple(rest_flat[3 * v:3 * v + 3]) for v in range(W)]
    tf = asset.read(surface["triangles"])
    tris = [tuple(tf[3 * t:3 * t + 3]) for t in range(len(tf) // 3)]

    # Step 2 (and M̄_w of step 9: the upper-left 3x3 parts of the same joint matrices, same weights).
    # p stays the LBS positions of all welded vertices; step 8 copies it into y.
    p, Mbar, Mbar0 = [], [], []
    for w in range(W):
        r = reps[w]
        acc = [0.0, 0.0, 0.0]
        mb = [[0.0, 0.0, 0.0] for _ in range(3)]
        mb0 = [[0.0, 0.0, 0.0] for _ in range(3)]
        b = bind[r]
        for j, om in influences[r]:
            m = M[j]
            for row in range(3):
                acc[row] += om * (m[row][0] * b[0] + m[row][1] * b[1] + m[row][2] * b[2] + m[row][3])
                for col in range(3):
                    mb[row][col] += om * m[row][col]
                    mb0[row][col] += om * M0[j][row][col]
        p.append(tuple(acc))
        Mbar.append(mb)
        Mbar0.append(mb0)

    # Step 3.
    if ext["features"].get("terms") != "quadratic":
        raise ValueError(f"features.terms is {ext['features'].get('terms')!r}; the spec's version 1 knows only \"quadratic\"")
    fj = ext["features"]["joints"]
    x = []
    for j, n in enumerate(fj):
        q = ext["features"]["restRotations"][j]
        th = log_rot(mat3_mul(rot(local[n]), transpose3(quat_to_mat(q))))
        x.extend([th[0], th[1], th[2], th[0] ** 2, th[1] ** 2, th[2] ** 2, th[0] * th[1], th[0] * th[2], th[1] * th[2]])
    x.append(1.0)
    F = pred["featureCount"]
    assert len(x) == F, f"featureCount {F} but the spec's features give {len(x)}"

    # Step 4.
    tmin, tmax = ext["torque"]["min"], ext["torque"]["max"]
    tau_hat = (torque - tmin) / (tmax - tmin)
    fr = clamp01(poly(ext["blend"]["rotation"], tau_hat))
    fs = clamp01(poly(ext["blend"]["scaleShear"], tau_hat))

    # Step 5.
    free = asset.read(poisson["freeVertices"])
    active = asset.read(poisson["activeTriangles"])
    areas = asset.read(poisson["areas"])
    vinv_flat = asset.read(pred["restFrameInverses"])
    pmin, pmax = asset.read(pred["min"]), asset.read(pred["max"])
    paper = ext["formulation"] == "paper"
    linear = ext["formulation"] == "rest-linear"
    rest = ext["formulation"] == "rest" or linear  # both solve in rest space (steps 6 and 8)
    if paper:
        fnodes = pred["frames"]["nodes"]
        tframe = asset.read(pred["frames"]["triangleFrames"])
        Q = [[[1.0 if r == c else 0.0 for c in range(3)] for r in range(3)] if n < 0 else
             mat3_mul(rot(world[n]), transpose3(rot(rest_world[n]))) for n in fnodes]
    D = []
    for k, t in enumerate(active):
        ymin = [sum(pmin[9 * F * k + F * r + i] * x[i] for i in range(F)) for r in range(9)]
        ymax = [sum(pmax[9 * F * k + F * r + i] * x[i] for i in range(F)) for r in range(9)]
        S = sym([(1 - fs) * ymin[3 + i] + fs * ymax[3 + i] for i in range(6)])
        if linear:  # step 5 for "rest-linear": D = [r]x + S, r blended linearly
            rx, ry, rz = [(1 - fr) * ymin[i] + fr * ymax[i] for i in range(3)]
            skew = [[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]]
            D.append([[S[r][c] + skew[r][c] for c in range(3)] for r in range(3)])
            continue
        R = quat_to_mat(slerp_shorter(exp_quat(ymin[0:3]), exp_quat(ymax[0:3]), fr))
        if paper:
            B = Q[tframe[k]]
        elif rest:
            B = [[1.0 if r == c else 0.0 for c in range(3)] for r in range(3)]
        else:
            c0, c1, c2 = tris[t]
            vinv = [[vinv_flat[9 * k + 3 * c + r] for c in range(3)] for r in range(3)]
            B = mat3_mul(frame(p[c0], p[c1], p[c2]), vinv)
        D.append(mat3_mul(mat3_mul(B, R), S))

    # Step 6.
    N = len(free)
    is_free = [False] * W
    for v in free:
        is_free[v] = True
    off = asset.read(poisson["incidenceOffsets"])
    inc_t = asset.read(poisson["incidenceTriangles"])
    inc_c = asset.read(poisson["incidenceCorners"])
    b = []
    for f in range(N):
        acc = [0.0, 0.0, 0.0]
        for i in range(off[f], off[f + 1]):
            t, c = inc_t[i], inc_c[i]
            tri = tris[active[t]]
            v, o1, o2 = tri[c], tri[(c + 1) % 3], tri[(c + 2) % 3]
            e = tuple(2 * xhat[v][r] - xhat[o1][r] - xhat[o2][r] for r in range(3))
            term = list(mat3_vec(D[t], e))
            for o in (o1, o2):
                if not is_free[o]:
                    for r in range(3):
                        term[r] += xhat[o][r] if rest else p[o][r]
            for r in range(3):
                acc[r] += areas[t] * term[r]
        b.append(acc)

    # Step 7.
    fac = poisson["factor"]
    perm = asset.read(fac["permutation"])
    cp = asset.read(fac["columnPointers"])
    rows = asset.read(fac["rowIndices"])
    vals = asset.read(fac["values"])
    z = [list(b[perm[i]]) for i in range(N)]
    for j in range(N):
        d = vals[cp[j]]
        z[j] = [c / d for c in z[j]]
        for q in range(cp[j] + 1, cp[j + 1]):
            zr = z[rows[q]]
            for c in range(3):
                zr[c] -= vals[q] * z[j][c]
    for j in range(N - 1, -1, -1):
        s = list(z[j])
        for q in range(cp[j] + 1, cp[j + 1]):
            for c in range(3):
                s[c] -= vals[q] * z[rows[q]][c]
        d = vals[cp[j]]
        z[j] = [c / d for c in s]
    Y = [None] * N
    for i in range(N):
        Y[perm[i]] = z[i]

    # Step 8.
    y = list(p)
    for f, v in enumerate(free):
        if rest:  # the rest-space result's offset, skinned: p + L(G) L(G0)^-1 (Y - x^)
            d = mat3_vec(inverse3(Mbar0[v]), sub(Y[f], xhat[v]))
            y[v] = tuple(p[v][r] + mat3_vec(Mbar[v], d)[r] for r in range(3))
        else:
            y[v] = tuple(Y[f])

    # Step 9.
    def one_ring(q):
        """Per welded vertex: the sum over the welded triangles with a corner at it of (q1 - q0) x (q2 - q0)."""
        acc = [[0.0, 0.0, 0.0] for _ in range(W)]
        for c0, c1, c2 in tris:
            fn = cross(sub(q[c1], q[c0]), sub(q[c2], q[c0]))
            for v in (c0, c1, c2):
                for r in range(3):
                    acc[v][r] += fn[r]
        return [tuple(a) for a in acc]

    if len(authored) != len(weld):
        raise ValueError(f"the mesh has {len(authored)} vertices, surface.weldMap {len(weld)}")
    s0 = one_ring(p)  # LBS positions (step 2)
    s1 = one_ring(y)  # final positions (step 8)
    # NORMAL counts only when every primitive has it; otherwise the bind shape's one-ring normals.
    bind_normals = None
    if any(a is None for a in authored):
        bind_normals = [normalize(a) for a in one_ring([bind[reps[u]] for u in range(W)])]
    normals = []
    for v in range(len(weld)):
        w = weld[v]
        n0 = authored[v] if bind_normals is None else bind_normals[w]
        m = normalize(mat3_vec(Mbar[w], n0))
        n = m
        l0, l1 = length(s0[w]), length(s1[w])
        if l0 > 0 and l1 > 0:
            a_hat = tuple(c / l0 for c in s0[w])
            b_hat = tuple(c / l1 for c in s1[w])
            g = dot(a_hat, b_hat)
            k = cross(a_hat, b_hat)
            if 1 + g > 1e-6:
                km = cross(k, m)
                kd = dot(k, m) / (1 + g)
                n = normalize(tuple(g * m[r] + km[r] + k[r] * kd for r in range(3)))
        normals.append(n)

    # Step 10.
    return [y[weld[v]] for v in range(len(weld))], normals, xhat


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fitted")
    ap.add_argument("--pose", required=True)
    ap.add_argument("--torque", type=float, required=True)
    ap.add_argument("--compare", required=True)
    ap.add_argument("--tolerance", type=float, default=1e-5)
    args = ap.parse_args()

    asset = tsk_gltf.Asset(args.fitted)
    pose_json, _, _ = tsk_gltf.read_container(args.pose)
    positions, normals, xhat = evaluate(asset, pose_json, args.torque)

    posed = tsk_gltf.Asset(args.compare)
    ref_p, ref_n = [], []
    for prim in posed.json["meshes"][0]["primitives"]:
        a = posed.read(prim["attributes"]["POSITION"])
        n = posed.read(prim["attributes"]["NORMAL"])
        ref_p.extend(tuple(a[3 * i:3 * i + 3]) for i in range(len(a) // 3))
        ref_n.extend(tuple(n[3 * i:3 * i + 3]) for i in range(len(n) // 3))
    if len(ref_p) != len(positions):
        print(f"FAIL {args.compare}: {len(ref_p)} vertices, the spec's evaluation gives {len(positions)}")
        return 1
    lo = [min(v[c] for v in xhat) for c in range(3)]
    hi = [max(v[c] for v in xhat) for c in range(3)]
    diag = length(sub(hi, lo))
    dp = max((length(sub(a, b)), i) for i, (a, b) in enumerate(zip(positions, ref_p)))
    dn = max((length(sub(a, b)), i) for i, (a, b) in enumerate(zip(normals, ref_n)))
    ok = dp[0] <= args.tolerance * diag and dn[0] <= 10 * args.tolerance
    print(f"{'ok  ' if ok else 'FAIL'} {args.fitted} at {os.path.basename(args.pose)}, torque {args.torque:g}: the spec's evaluation "
          f"vs torqueskin pose: max position deviation {dp[0]:.3g} (vertex {dp[1]}; {dp[0] / diag:.3g} of the size {diag:.3g}), "
          f"max normal deviation {dn[0]:.3g} (vertex {dn[1]})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
