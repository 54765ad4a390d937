#!/usr/bin/env python3
"""Checks the "Validation" rules of schemas/README.md on assets written by `torqueskin fit`, with an
implementation of its own (plain Python, no torqueskin code): accessor formats and counts, index
ranges, the weld map, the Poisson incidence, the factor's structure and that L·Lᵀ reproduces
P·L_ff·Pᵀ, rest areas and rest frame inverses against restPositions, paper-formulation frames.

  check_tsk_conformance.py FILE.glb|.gltf...

Each failure is printed as "FAIL <file>: <JSON pointer>: [rule] <what>". Exit 0 when every asset
conforms, 1 otherwise.
"""

import math
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402

NAME = "TSK_torque_skinning"
UINT, USHORT, UBYTE, FLOAT = 5125, 5123, 5121, 5126
ALIGN = {UINT: 4, USHORT: 2, UBYTE: 1, FLOAT: 4}


class Checker:
    def __init__(self, path):
        self.path = path
        self.asset = tsk_gltf.Asset(path)
        self.doc = self.asset.json
        self.failures = 0

    def fail(self, ptr, rule, what):
        self.failures += 1
        if self.failures <= 50:
            print(f"FAIL {self.path}: {ptr}: [{rule}] {what}")

    # --- accessors -------------------------------------------------------------------------------
    def accessor(self, obj, ptr, key, component_type, type_, count):
        """Reads obj[key] as an accessor with the given format; count None = any. Returns the values or None."""
        where = f"{ptr}/{key}"
        if key not in obj:
            self.fail(where, "V1", "required")
            return None
        index = obj[key]
        accessors = self.doc.get("accessors", [])
        if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < len(accessors):
            self.fail(where, "V7", f"accessor {index!r} does not exist")
            return None
        acc = accessors[index]
        ok = True
        if acc.get("componentType") != component_type:
            self.fail(where, "V7", f"accessor {index} has componentType {acc.get('componentType')}, expected {component_type} "
                      f"({tsk_gltf.COMPONENT_NAME[component_type]})")
            ok = False
        if acc.get("type") != type_:
            self.fail(where, "V7", f"accessor {index} has type {acc.get('type')}, expected {type_}")
            ok = False
        if count is not None and acc.get("count") != count:
            self.fail(where, "V7", f"accessor {index} has count {acc.get('count')}, expected {count}")
            ok = False
        if acc.get("count", 0) < 1:
            self.fail(where, "V7", f"accessor {index} has count {acc.get('count')} (glTF requires at least 1)")
            ok = False
        if acc.get("normalized", False):
            self.fail(where, "V7", f"accessor {index} is normalized")
        if "sparse" in acc:
            self.fail(where, "V7", f"accessor {index} is sparse")
            ok = False
        if "bufferView" not in acc:
            self.fail(where, "V7", f"accessor {index} has no bufferView")
            ok = False
        else:
            view = self.doc["bufferViews"][acc["bufferView"]]
            if "byteStride" in view:
                self.fail(where, "V7", f"bufferView {acc['bufferView']} of accessor {index} has a byteStride")
            if "target" in view:
                self.fail(where, "V7", f"bufferView {acc['bufferView']} of accessor {index} has a target")
            offset = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
            if offset % ALIGN.get(component_type, 1):
                self.fail(where, "V7", f"accessor {index} starts at byte {offset}, not aligned to its component size")
        if not ok:
            return None
        values = self.asset.read(index)
        if component_type == FLOAT:
            bad = [i for i, x in enumerate(values) if not math.isfinite(x)]
            if bad:
                self.fail(where, "V7", f"accessor {index}: {len(bad)} non-finite values, the first at element {bad[0]}")
        return values

    # --- the rules ---------------------------------------------------------------------------------
    def check_node(self, node_index, ext):
        base = f"/nodes/{node_index}/extensions/{NAME}"
        nodes = self.doc.get("nodes", [])
        node = nodes[node_index]
        n_nodes = len(nodes)

        if NAME not in self.doc.get("extensionsUsed", []):
            self.fail("/extensionsUsed", "V2", f"does not list {NAME}")
        if "mesh" not in node or "skin" not in node:
            self.fail(f"/nodes/{node_index}", "V2", "the node carrying the extension must have a mesh and a skin")
            return
        if ext.get("version") != 1:
            self.fail(f"{base}/version", "V1", f"is {ext.get('version')!r}; this checker knows version 1")
            return
        if ext.get("skin") != node["skin"]:
            self.fail(f"{base}/skin", "V2", f"is {ext.get('skin')!r}, the node's skin is {node['skin']}")
        skin_joints = set(self.doc["skins"][node["skin"]]["joints"])
        paper = ext.get("formulation") == "paper"

        # Torque.
        torque = ext["torque"]
        j = torque["joint"]
        if not (isinstance(j, int) and 0 <= j < n_nodes):
            self.fail(f"{base}/torque/joint", "V3", f"{j!r} is not a node index")
        elif j not in skin_joints:
            self.fail(f"{base}/torque/joint", "V3", f"node {j} is not a joint of skin {node['skin']}")
        if not (math.isfinite(torque["min"]) and math.isfinite(torque["max"]) and torque["min"] < torque["max"]):
            self.fail(f"{base}/torque", "V3", f"min {torque['min']} must be smaller than max {torque['max']}")

        # Features.
        if ext["features"].get("terms") != "quadratic":
            self.fail(f"{base}/features/terms", "V4", f"is {ext['features'].get('terms')!r}; version 1 knows only \"quadratic\"")
            return
        joints = ext["features"]["joints"]
        rots = ext["features"]["restRotations"]
        if len(joints) != len(rots):
            self.fail(f"{base}/features", "V4", f"{len(joints)} joints but {len(rots)} restRotations")
        if len(set(joints)) != len(joints):
            self.fail(f"{base}/features/joints", "V4", "holds a node twice")
        for i, fj in enumerate(joints):
            if not (isinstance(fj, int) and 0 <= fj < n_nodes):
                self.fail(f"{base}/features/joints/{i}", "V4", f"{fj!r} is not a node index")
            elif fj not in skin_joints:
                self.fail(f"{base}/features/joints/{i}", "V4", f"node {fj} is not a joint of the skin")
        for i, q in enumerate(rots):
            if not all(tsk_gltf.is_float32(c) for c in q):
                self.fail(f"{base}/features/restRotations/{i}", "V4", "components must be float32 values")
            length = math.sqrt(sum(c * c for c in q))
            if abs(length - 1.0) > 1e-5:
                self.fail(f"{base}/features/restRotations/{i}", "V4", f"|q| = {length}, not a unit quaternion")
        F = 9 * len(joints) + 1  # 9 terms per feature joint + the constant (README "Pose features")

        # Blend.
        for key in ("rotation", "scaleShear"):
            c = ext["blend"][key]
            if not 1 <= len(c) <= 4 or not all(tsk_gltf.is_float32(x) for x in c):
                self.fail(f"{base}/blend/{key}", "V5", "must hold 1 to 4 float32 coefficients")

        # Surface.
        sp = f"{base}/surface"
        surface = ext["surface"]
        W = surface["vertexCount"]
        mesh = self.doc["meshes"][node["mesh"]]
        gltf_vertices = sum(self.doc["accessors"][p["attributes"]["POSITION"]]["count"] for p in mesh["primitives"])
        weld = self.accessor(surface, sp, "weldMap", UINT, "SCALAR", gltf_vertices)
        reps = self.accessor(surface, sp, "representatives", UINT, "SCALAR", W)
        rest = self.accessor(surface, sp, "restPositions", FLOAT, "VEC3", W)
        tris_flat = self.accessor(surface, sp, "triangles", UINT, "SCALAR", None)
        if weld is not None:
            bad = [v for v, w in enumerate(weld) if w >= W]
            if bad:
                self.fail(f"{sp}/weldMap", "V6", f"element {bad[0]} is out of range ({len(bad)} in all)")
        if weld is not None and reps is not None:
            for w, r in enumerate(reps):
                if r >= gltf_vertices or weld[r] != w:
                    self.fail(f"{sp}/representatives", "V6", f"element {w} ({r}) is not a glTF vertex welded to {w}")
                    break
        if weld is not None and reps is not None:
            self.check_weld_positions(sp, mesh, weld, reps)
        tris = []
        if tris_flat is not None:
            if len(tris_flat) % 3:
                self.fail(f"{sp}/triangles", "V6", "count is not a multiple of 3")
            tris = [tuple(tris_flat[3 * t:3 * t + 3]) for t in range(len(tris_flat) // 3)]
            for t, tri in enumerate(tris):
                if max(tri) >= W or len(set(tri)) != 3:
                    self.fail(f"{sp}/triangles", "V6", f"triangle {t} {tri} has a corner out of range or two equal corners")
                    tris = []
                    break
        if rest is None or not tris:
            return
        X = [tuple(rest[3 * v:3 * v + 3]) for v in range(W)]

        # Poisson system.
        pp = f"{base}/poisson"
        poisson = ext["poisson"]
        free = self.accessor(poisson, pp, "freeVertices", UINT, "SCALAR", None)
        if free is None:
            return
        N = len(free)
        if any(free[i] >= W for i in range(N)) or any(free[i] <= free[i - 1] for i in range(1, N)):
            self.fail(f"{pp}/freeVertices", "V8", "must be strictly ascending welded vertex indices")
            return
        free_index = [-1] * W
        for f, v in enumerate(free):
            free_index[v] = f
        active = self.accessor(poisson, pp, "activeTriangles", UINT, "SCALAR", None)
        if active is None:
            return
        A = len(active)
        expected_active = [t for t, tri in enumerate(tris) if any(free_index[v] >= 0 for v in tri)]
        if active != expected_active:
            self.fail(f"{pp}/activeTriangles", "V9", f"must list exactly the {len(expected_active)} triangles with a free corner, ascending "
                      f"(it lists {A})")
            return
        areas = self.accessor(poisson, pp, "areas", FLOAT, "SCALAR", A)
        if areas is not None:
            for k, t in enumerate(active):
                a, b, c = (X[v] for v in tris[t])
                ref = 0.5 * norm(cross(sub(b, a), sub(c, a)))
                if not areas[k] > 0 or abs(areas[k] - ref) > 1e-5 * ref + 1e-30:
                    self.fail(f"{pp}/areas", "V10", f"element {k} is {areas[k]}, the rest area from restPositions is {ref}")
                    break
        offsets = self.accessor(poisson, pp, "incidenceOffsets", UINT, "SCALAR", N + 1)
        if offsets is None:
            return
        if offsets[0] != 0 or any(offsets[i + 1] < offsets[i] for i in range(N)):
            self.fail(f"{pp}/incidenceOffsets", "V11", "must start at 0 and not decrease")
            return
        I = offsets[N]
        inc_t = self.accessor(poisson, pp, "incidenceTriangles", UINT, "SCALAR", I)
        inc_c = self.accessor(poisson, pp, "incidenceCorners", UBYTE, "SCALAR", I)
        if inc_t is None or inc_c is None:
            return
        expected = [set() for _ in range(N)]
        for k, t in enumerate(active):
            for c, v in enumerate(tris[t]):
                if free_index[v] >= 0:
                    expected[free_index[v]].add((k, c))
        for f in range(N):
            got = [(inc_t[i], inc_c[i]) for i in range(offsets[f], offsets[f + 1])]
            if len(set(got)) != len(got) or set(got) != expected[f]:
                self.fail(f"{pp}/incidenceTriangles", "V11", f"the list of free vertex {f} (welded {free[f]}) is not exactly its "
                          f"{len(expected[f])} (active triangle, corner) incidences")
                return
        if areas is None:
            return
        self.check_factor(pp, poisson["factor"], N, active, tris, areas, free_index)

        # Predictors.
        pr = f"{base}/predictors"
        pred = ext["predictors"]
        if pred["featureCount"] != F:
            self.fail(f"{pr}/featureCount", "V13", f"is {pred['featureCount']}, 9 × {len(joints)} + 1 = {F}")
            return
        vinv = self.accessor(pred, pr, "restFrameInverses", FLOAT, "MAT3", A)
        self.accessor(pred, pr, "min", FLOAT, "SCALAR", 9 * F * A)
        self.accessor(pred, pr, "max", FLOAT, "SCALAR", 9 * F * A)
        if vinv is not None:
            worst = 0.0
            for k, t in enumerate(active):
                V = frame(*(X[v] for v in tris[t]))
                M = [[vinv[9 * k + 3 * c + r] for c in range(3)] for r in range(3)]  # column-major
                P = matmul(M, V)
                worst = max(worst, max(abs(P[r][c] - (1.0 if r == c else 0.0)) for r in range(3) for c in range(3)))
            if worst > 1e-3:
                self.fail(f"{pr}/restFrameInverses", "V13", f"V⁻¹·V differs from I by {worst:g} (V from restPositions)")
        if paper:
            if "frames" not in pred:
                self.fail(f"{pr}/frames", "V14", "required for the paper formulation")
                return
            fnodes = pred["frames"]["nodes"]
            if len(set(fnodes)) != len(fnodes) or any(not (isinstance(n, int) and -1 <= n < n_nodes) for n in fnodes):
                self.fail(f"{pr}/frames/nodes", "V14", "must hold distinct node indices or -1")
            tf = self.accessor(pred["frames"], f"{pr}/frames", "triangleFrames", USHORT, "SCALAR", A)
            if tf is not None and any(x >= len(fnodes) for x in tf):
                self.fail(f"{pr}/frames/triangleFrames", "V14", "an element is not an index into frames.nodes")

    def check_weld_positions(self, sp, mesh, weld, reps):
        positions = []
        for p in mesh["primitives"]:
            vals = self.asset.read(p["attributes"]["POSITION"])
            positions.extend(tuple(vals[3 * i:3 * i + 3]) for i in range(len(vals) // 3))
        if len(positions) != len(weld):
            return
        lo = [min(p[c] for p in positions) for c in range(3)]
        hi = [max(p[c] for p in positions) for c in range(3)]
        tol = 1e-6 * norm(sub(hi, lo)) * (1 + 1e-9)
        for v, w in enumerate(weld):
            d = norm(sub(positions[v], positions[reps[w]]))
            if d > tol and not mesh_has_morphs(mesh):
                self.fail(f"{sp}/weldMap", "V6", f"glTF vertex {v} is welded to {w} but lies {d:g} from its representative")
                return

    def check_factor(self, pp, factor, N, active, tris, areas, free_index):
        fp = f"{pp}/factor"
        if factor["size"] != N:
            self.fail(f"{fp}/size", "V12", f"is {factor['size']}, the number of free vertices is {N}")
            return
        perm = self.accessor(factor, fp, "permutation", UINT, "SCALAR", N)
        cp = self.accessor(factor, fp, "columnPointers", UINT, "SCALAR", N + 1)
        if perm is None or cp is None:
            return
        if sorted(perm) != list(range(N)):
            self.fail(f"{fp}/permutation", "V12", f"is not a permutation of 0..{N - 1}")
            return
        if cp[0] != 0 or any(cp[j + 1] <= cp[j] for j in range(N)):
            self.fail(f"{fp}/columnPointers", "V12", "must start at 0 and strictly increase")
            return
        nnz = cp[N]
        rows = self.accessor(factor, fp, "rowIndices", UINT, "SCALAR", nnz)
        vals = self.accessor(factor, fp, "values", FLOAT, "SCALAR", nnz)
        if rows is None or vals is None:
            return
        for j in range(N):
            b0, b1 = cp[j], cp[j + 1]
            if rows[b0] != j or not vals[b0] > 0:
                self.fail(fp, "V12", f"column {j} must start with its diagonal entry, positive")
                return
            if any(rows[i] <= rows[i - 1] or rows[i] >= N for i in range(b0 + 1, b1)):
                self.fail(f"{fp}/rowIndices", "V12", f"column {j} must have strictly ascending rows below the diagonal")
                return

        # P·L_ff·Pᵀ = L·Lᵀ: compare L·(Lᵀ·(P v)) with P·(L_ff·v) for random v (L_ff from areas and triangles).
        def lff_times(v):
            out = [0.0] * N
            for k, t in enumerate(active):
                a = areas[k]
                tri = tris[t]
                for i in range(3):
                    fi = free_index[tri[i]]
                    if fi < 0:
                        continue
                    out[fi] += 2.0 * a * v[fi]
                    for jj in range(3):
                        fj = free_index[tri[jj]]
                        if jj != i and fj >= 0:
                            out[fi] -= a * v[fj]
            return out

        rng = random.Random(1234)
        worst = 0.0
        for _ in range(3):
            v = [rng.uniform(-1.0, 1.0) for _ in range(N)]
            rhs = lff_times(v)
            prhs = [rhs[perm[i]] for i in range(N)]
            pv = [v[perm[i]] for i in range(N)]
            lt = [0.0] * N  # Lᵀ (P v)
            for j in range(N):
                s = 0.0
                for p in range(cp[j], cp[j + 1]):
                    s += vals[p] * pv[rows[p]]
                lt[j] = s
            llt = [0.0] * N  # L · lt
            for j in range(N):
                for p in range(cp[j], cp[j + 1]):
                    llt[rows[p]] += vals[p] * lt[j]
            scale = max(abs(x) for x in prhs) or 1.0
            worst = max(worst, max(abs(llt[i] - prhs[i]) for i in range(N)) / scale)
        if worst > 1e-4:
            self.fail(fp, "V12", f"L·Lᵀ does not reproduce P·L_ff·Pᵀ (relative error {worst:g})")


def mesh_has_morphs(mesh):
    return any(p.get("targets") for p in mesh["primitives"])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def frame(x0, x1, x2):
    """V = [x1 − x0, x2 − x0, n/√|n|] as rows[r][c]."""
    e1, e2 = sub(x1, x0), sub(x2, x0)
    n = cross(e1, e2)
    s = math.sqrt(norm(n))
    n3 = tuple(c / s for c in n) if s > 0 else (0.0, 0.0, 0.0)
    return [[e1[r], e2[r], n3[r]] for r in range(3)]


def matmul(A, B):
    return [[sum(A[r][i] * B[i][c] for i in range(3)) for c in range(3)] for r in range(3)]


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    total = 0
    for path in sys.argv[1:]:
        try:
            ch = Checker(path)
            found = tsk_gltf.tsk_extensions(ch.doc)
            if not found:
                ch.fail("/nodes", "V2", f"no node carries {NAME}")
            for node, ext in found:
                ch.check_node(node, ext)
        except (OSError, ValueError, KeyError, TypeError, IndexError, tsk_gltf.GltfError) as e:
            print(f"FAIL {path}: cannot check the asset: {type(e).__name__}: {e}")
            total += 1
            continue
        if ch.failures == 0:
            print(f"ok   {path}: conforms to the Validation rules of schemas/README.md")
        total += ch.failures
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
