#!/usr/bin/env python3
"""Checks on what `torqueskin fit` writes, beyond the extension itself:

  check_fit_output.py preserved RIG OUT    OUT is RIG kept as it was plus the extension: the same JSON
                                           once the extension, its name in extensionsUsed, the appended
                                           accessors/bufferViews and the buffer list are set aside (the
                                           writer merges buffers and writes every byteOffset), and every
                                           bufferView of RIG holds the same bytes in OUT.
  check_fit_output.py same A.glb B.gltf    A and B are the same asset in two containers: equal JSON but
                                           for buffers[0].uri, and equal binary data.

Exit 0 when the check passes, 1 otherwise (the reason on stdout).
"""

import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402

NAME = "TSK_torque_skinning"


def first_difference(a, b, path=""):
    """JSON pointer of the first difference between two JSON values, or None."""
    if type(a) is not type(b) and not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
        return path or "/"
    if isinstance(a, dict):
        for k in list(a.keys()) + [k for k in b.keys() if k not in a]:
            if k not in a or k not in b:
                return f"{path}/{k}"
            d = first_difference(a[k], b[k], f"{path}/{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}/{i}")
            if d:
                return d
        return None
    return None if a == b else (path or "/")


def preserved(rig_path, out_path):
    rig, out = tsk_gltf.Asset(rig_path), tsk_gltf.Asset(out_path)
    r, o = copy.deepcopy(rig.json), copy.deepcopy(out.json)
    carriers = [i for i, _ in tsk_gltf.tsk_extensions(o)]
    if not carriers:
        print(f"FAIL {out_path}: no node carries {NAME}")
        return 1
    for i in carriers:
        exts = o["nodes"][i]["extensions"]
        del exts[NAME]
        if not exts and "extensions" not in rig.json["nodes"][i]:
            del o["nodes"][i]["extensions"]
    used = [e for e in o.get("extensionsUsed", []) if e != NAME or e in rig.json.get("extensionsUsed", [])]
    if used or "extensionsUsed" in r:
        o["extensionsUsed"] = used
    else:
        o.pop("extensionsUsed", None)
    n_acc, n_views = len(r.get("accessors", [])), len(r.get("bufferViews", []))
    for key, n in (("accessors", n_acc), ("bufferViews", n_views)):
        if key in o:
            o[key] = o[key][:n]
            if not o[key] and key not in r:
                del o[key]
    for view in r.get("bufferViews", []):
        view.setdefault("byteOffset", 0)
    for view in o.get("bufferViews", []):
        view["buffer"] = 0
    for view in r.get("bufferViews", []):
        view["buffer"] = 0
    r.pop("buffers", None)
    o.pop("buffers", None)
    # Relative image URIs are rebased to the output's folder: compare them as resolved paths.
    for doc, base in ((r, rig_path), (o, out_path)):
        for image in doc.get("images", []):
            uri = image.get("uri")
            if uri and not uri.startswith("data:") and "://" not in uri:
                image["uri"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(base)), uri))
    d = first_difference(r, o)
    if d:
        print(f"FAIL {out_path}: differs from the rig {rig_path} at {d} (beyond the extension and its data)")
        return 1
    for i, view in enumerate(rig.json.get("bufferViews", [])):
        start = view.get("byteOffset", 0)
        want = rig.buffers[view["buffer"]][start:start + view["byteLength"]]
        ov = out.json["bufferViews"][i]
        got = out.buffers[ov["buffer"]][ov["byteOffset"]:ov["byteOffset"] + ov["byteLength"]]
        if want != got:
            print(f"FAIL {out_path}: /bufferViews/{i} holds other bytes than in the rig {rig_path}")
            return 1
    print(f"ok   {out_path}: the rig {os.path.basename(rig_path)} is kept as it was ({n_acc} accessors, {n_views} bufferViews), "
          f"plus {len(out.json['accessors']) - n_acc} accessors of the extension")
    return 0


def same(a_path, b_path):
    a, b = tsk_gltf.Asset(a_path), tsk_gltf.Asset(b_path)
    ja, jb = copy.deepcopy(a.json), copy.deepcopy(b.json)
    for j in (ja, jb):
        for buf in j.get("buffers", []):
            buf.pop("uri", None)
    d = first_difference(ja, jb)
    if d:
        print(f"FAIL {a_path} and {b_path}: the JSON differs at {d}")
        return 1
    if a.buffers[0][:a.json["buffers"][0]["byteLength"]] != b.buffers[0][:b.json["buffers"][0]["byteLength"]]:
        print(f"FAIL {a_path} and {b_path}: the binary data differs")
        return 1
    print(f"ok   {a_path} and {b_path} hold the same asset")
    return 0


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("preserved", "same"):
        print(__doc__)
        return 2
    try:
        return (preserved if sys.argv[1] == "preserved" else same)(sys.argv[2], sys.argv[3])
    except (OSError, ValueError, KeyError, tsk_gltf.GltfError) as e:
        print(f"FAIL {sys.argv[3]}: cannot compare: {type(e).__name__}: {e}")
        return 1


if __name__ == "__main__":
    sys.exit(main())
