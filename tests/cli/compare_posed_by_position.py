"""Compares two posed meshes written by `torqueskin pose` whose vertices are numbered differently
(an asset and a copy another tool rewrote, with the model re-attached): vertices are paired by position
in the two meshes posed at the rest pose, then the posed positions are compared through that pairing.

Usage: compare_posed_by_position.py REF_REST NEW_REST REF_POSED NEW_POSED TOLERANCE
Exit 0 when every vertex of NEW pairs with one of REF within TOLERANCE × the bounding-box diagonal of
REF_POSED at the rest pose and every posed pair lies within TOLERANCE × REF_POSED's diagonal; prints the
figures either way.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import tsk_gltf  # noqa: E402


def positions(path):
    a = tsk_gltf.Asset(path)
    out = []
    for mesh in a.json["meshes"]:
        for prim in mesh["primitives"]:
            out.append(np.array(a.read(prim["attributes"]["POSITION"]), dtype=np.float64).reshape(-1, 3))
    return np.concatenate(out)


def diagonal(p):
    return float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))


def nearest(ref, query):
    """Index of the nearest ref point per query point, and the distance (chunked brute force)."""
    idx = np.empty(len(query), dtype=np.int64)
    dist = np.empty(len(query))
    for s in range(0, len(query), 512):
        d = np.linalg.norm(query[s : s + 512, None, :] - ref[None, :, :], axis=2)
        idx[s : s + 512] = d.argmin(axis=1)
        dist[s : s + 512] = d.min(axis=1)
    return idx, dist


def main():
    ref_rest, new_rest, ref_posed, new_posed = (positions(p) for p in sys.argv[1:5])
    tol = float(sys.argv[5])
    diag_rest, diag = diagonal(ref_rest), diagonal(ref_posed)
    pair, dist = nearest(ref_rest, new_rest)
    err = np.linalg.norm(new_posed - ref_posed[pair], axis=1)
    pairing, worst = dist.max() / diag_rest, err.max() / diag
    print(
        f"{len(new_rest)} vertices paired with {len(np.unique(pair))} of {len(ref_rest)}: pairing distance max {pairing:.3g}, "
        f"posed difference max {worst:.3g}, mean {err.mean() / diag:.3g} of the bounding-box diagonal ({diag:.4g})"
    )
    ok = pairing <= tol and worst <= tol and len(np.unique(pair)) == len(np.unique(ref_rest, axis=0))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
