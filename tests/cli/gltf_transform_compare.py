"""Compares the posed result of a glTF-Transform output with that of its fitted input.

  python3 gltf_transform_compare.py FITTED_IN.glb POSED_IN.glb FITTED_OUT.glb POSED_OUT.glb [TOLERANCE]

POSED_* are `torqueskin pose` outputs of FITTED_* at the same pose and torque. The glTF vertices of the
output are matched to the input's by their bind POSITION (the fitted files' mesh carrying
TSK_torque_skinning): in the same order when the command kept it, else by exact position (a command
that renumbered or merged exact duplicates, e.g. `weld`; vertices at one position are one welded vertex,
so they pose alike). Prints the largest distance as a fraction of the input's posed bounding-box
diagonal; exit status 1 when it exceeds TOLERANCE (default 1e-6) or the vertices cannot be matched.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tsk_gltf import Asset, tsk_extensions  # noqa: E402


def mesh_positions(asset, mesh_index):
    out = []
    for prim in asset.json["meshes"][mesh_index]["primitives"]:
        flat = asset.read(prim["attributes"]["POSITION"])
        out.extend(tuple(flat[i:i + 3]) for i in range(0, len(flat), 3))
    return out


def fitted_bind(path):
    a = Asset(path)
    nodes = tsk_extensions(a.json)
    if len(nodes) != 1:
        sys.exit(f"{path}: {len(nodes)} nodes carry TSK_torque_skinning, expected 1")
    return mesh_positions(a, a.json["nodes"][nodes[0][0]]["mesh"])


def posed(path):
    a = Asset(path)
    if len(a.json.get("meshes", [])) != 1:
        sys.exit(f"{path}: expected one posed mesh")
    return mesh_positions(a, 0)


def main():
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    fin, pin, fout, pout = sys.argv[1:5]
    tol = float(sys.argv[5]) if len(sys.argv) == 6 else 1e-6
    bind_in, bind_out = fitted_bind(fin), fitted_bind(fout)
    posed_in, posed_out = posed(pin), posed(pout)
    if len(bind_in) != len(posed_in) or len(bind_out) != len(posed_out):
        sys.exit("posed and fitted vertex counts differ")
    if bind_in == bind_out:
        match = list(range(len(bind_out)))
        how = "same vertex order"
    else:
        first = {}
        for i, p in enumerate(bind_in):
            first.setdefault(p, i)
        missing = [i for i, p in enumerate(bind_out) if p not in first]
        if missing:
            print(f"FAIL: {len(missing)} output vertices have a bind position no input vertex has (first: {missing[0]})")
            sys.exit(1)
        match = [first[p] for p in bind_out]
        how = f"matched by bind position ({len(bind_in)} -> {len(bind_out)} vertices)"
    lo = [min(p[k] for p in posed_in) for k in range(3)]
    hi = [max(p[k] for p in posed_in) for k in range(3)]
    diag = math.dist(lo, hi)
    worst = max(math.dist(posed_out[i], posed_in[j]) for i, j in enumerate(match)) / diag
    print(f"max deviation {worst:.3g} of the diagonal ({how})")
    sys.exit(0 if worst <= tol else 1)


main()
