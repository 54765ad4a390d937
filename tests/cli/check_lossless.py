"""Checks that a fitted asset keeps everything of its rig that torqueskin does not own.

usage: check_lossless.py RIG FITTED [FITTED ...]

Equal after fitting: every top-level property (asset, scenes, meshes, skins, materials, textures,
images, samplers, animations, cameras, extras, extensions, extensionsRequired), every node except
that the skinned mesh node gains extensions.TSK_torque_skinning, every original accessor's JSON,
every original bufferView's JSON except its buffer/byteOffset (torqueskin merges buffers into one)
and the bytes of every original bufferView, so every decoded accessor value is unchanged (Draco
data included: its compressed bytes are carried verbatim). extensionsUsed gains exactly
TSK_torque_skinning. An image the rig references by a relative URI is embedded (a bufferView with the
file's bytes and a mimeType), so the output is complete in any folder.
Stdlib only.
"""
import base64
import json
import os
import struct
import sys
import urllib.parse

EXT = "TSK_torque_skinning"


def load(path):
    data = open(path, "rb").read()
    binchunk = None
    if data[:4] == b"glTF":
        at, doc = 12, None
        while at + 8 <= len(data):
            n, kind = struct.unpack_from("<II", data, at)
            chunk = data[at + 8:at + 8 + n]
            if kind == 0x4E4F534A:
                doc = json.loads(chunk)
            elif kind == 0x004E4942 and binchunk is None:
                binchunk = chunk
            at += 8 + n
    else:
        doc = json.loads(data)
    buffers = []
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            buffers.append(binchunk)
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            buffers.append(open(os.path.join(os.path.dirname(path), uri), "rb").read())
    return doc, buffers


def view_bytes(doc, buffers, i):
    v = doc["bufferViews"][i]
    off = v.get("byteOffset", 0)
    return buffers[v.get("buffer", 0)][off:off + v["byteLength"]]


def check(rig_path, out_path):
    rig, rig_buffers = load(rig_path)
    out, out_buffers = load(out_path)
    problems = []
    owned = {"buffers", "bufferViews", "accessors", "nodes", "extensionsUsed", "images"}
    for key in sorted(set(rig) | set(out)):
        if key in owned:
            continue
        if rig.get(key) != out.get(key):
            problems.append(f"top-level '{key}' changed")
    used = set(rig.get("extensionsUsed", [])) | {EXT}
    if set(out.get("extensionsUsed", [])) != used:
        problems.append(f"extensionsUsed is {out.get('extensionsUsed')}, expected {sorted(used)}")
    if EXT in out.get("extensionsRequired", []):
        problems.append("TSK_torque_skinning must not be required")
    if len(out["nodes"]) != len(rig["nodes"]):
        problems.append("node count changed")
    carriers = 0
    for i, (a, b) in enumerate(zip(rig["nodes"], out["nodes"])):
        b = json.loads(json.dumps(b))
        if EXT in b.get("extensions", {}):
            carriers += 1
            del b["extensions"][EXT]
            if not b["extensions"]:
                del b["extensions"]
        if a != b:
            problems.append(f"/nodes/{i} changed")
    if carriers != 1:
        problems.append(f"{carriers} nodes carry the extension, expected 1")
    for i, a in enumerate(rig.get("accessors", [])):
        if out["accessors"][i] != a:
            problems.append(f"/accessors/{i} JSON changed")
    for i, a in enumerate(rig.get("bufferViews", [])):
        b = out["bufferViews"][i]
        strip = lambda v: {k: x for k, x in v.items() if k not in ("buffer", "byteOffset")}
        if strip(a) != strip(b):
            problems.append(f"/bufferViews/{i} JSON changed")
        if view_bytes(rig, rig_buffers, i) != view_bytes(out, out_buffers, i):
            problems.append(f"/bufferViews/{i} bytes changed")
    # An image the rig references by a relative URI is embedded: a bufferView with the file's bytes.
    for i, a in enumerate(rig.get("images", [])):
        b = out["images"][i]
        external = "uri" in a and not a["uri"].startswith("data:") and "://" not in a["uri"]
        for k in a:
            if k == "uri" and external:
                if "uri" in b or "bufferView" not in b:
                    problems.append(f"/images/{i}: {a[k]} is not embedded")
                    continue
                with open(os.path.join(os.path.dirname(rig_path), urllib.parse.unquote(a[k])), "rb") as f:
                    if view_bytes(out, out_buffers, b["bufferView"]) != f.read():
                        problems.append(f"/images/{i}: the embedded bytes are not {a[k]}'s")
                if not b.get("mimeType", "").startswith("image/"):
                    problems.append(f"/images/{i}: the embedded image has no mimeType")
            elif k not in b or a[k] != b[k]:
                problems.append(f"/images/{i}/{k} changed")
        extra = set(b) - set(a) - ({"bufferView", "mimeType"} if external else set())
        if extra:
            problems.append(f"/images/{i} gained {sorted(extra)}")
    return problems


def main():
    rig = sys.argv[1]
    bad = False
    for out in sys.argv[2:]:
        problems = check(rig, out)
        for p in problems:
            print(f"{out}: {p}", file=sys.stderr)
        bad |= bool(problems)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
