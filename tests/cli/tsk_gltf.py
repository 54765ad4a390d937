"""Minimal, dependency-free glTF 2.0 reading for the CLI tests: the JSON of a .gltf or .glb, its
buffers (GLB BIN chunk, data URIs, files beside the asset) and typed accessor reads.

Independent of torqueskin's C++ reader on purpose: the tests use it to check what torqueskin writes.
"""

import base64
import json
import math
import os
import struct
import urllib.parse

GLB_MAGIC = 0x46546C67
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942

# componentType -> (struct code, size in bytes)
COMPONENT = {5120: ("b", 1), 5121: ("B", 1), 5122: ("h", 2), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
COMPONENT_NAME = {5120: "BYTE", 5121: "UNSIGNED_BYTE", 5122: "SHORT", 5123: "UNSIGNED_SHORT", 5125: "UNSIGNED_INT", 5126: "FLOAT"}
TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


class GltfError(Exception):
    pass


def read_container(path):
    """Returns (json_dict, glb_bin_bytes_or_None, raw_json_bytes)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) >= 4 and struct.unpack_from("<I", data, 0)[0] == GLB_MAGIC:
        if len(data) < 20:
            raise GltfError(f"{path}: truncated GLB header")
        _, version, total = struct.unpack_from("<III", data, 0)
        if version != 2:
            raise GltfError(f"{path}: GLB version {version}, expected 2")
        if total != len(data):
            raise GltfError(f"{path}: GLB header length {total} != file size {len(data)}")
        at, json_bytes, bin_bytes = 12, None, None
        while at + 8 <= total:
            length, kind = struct.unpack_from("<II", data, at)
            chunk = data[at + 8:at + 8 + length]
            if kind == CHUNK_JSON and json_bytes is None:
                json_bytes = chunk
            elif kind == CHUNK_BIN and bin_bytes is None:
                bin_bytes = chunk
            at += 8 + length
        if json_bytes is None:
            raise GltfError(f"{path}: GLB has no JSON chunk")
        return json.loads(json_bytes.decode("utf-8")), bin_bytes, json_bytes
    return json.loads(data.decode("utf-8")), None, data


class Asset:
    def __init__(self, path):
        self.path = path
        self.json, glb_bin, self.raw_json = read_container(path)
        self.buffers = []
        folder = os.path.dirname(os.path.abspath(path))
        for i, b in enumerate(self.json.get("buffers", [])):
            uri = b.get("uri")
            if uri is None:
                if i != 0 or glb_bin is None:
                    raise GltfError(f"{path}: /buffers/{i} has no uri and is not the GLB BIN chunk")
                data = glb_bin
            elif uri.startswith("data:"):
                data = base64.b64decode(uri.split(",", 1)[1])
            else:
                with open(os.path.join(folder, urllib.parse.unquote(uri)), "rb") as f:
                    data = f.read()
            if len(data) < b["byteLength"]:
                raise GltfError(f"{path}: /buffers/{i} holds {len(data)} bytes, byteLength is {b['byteLength']}")
            self.buffers.append(data)

    def accessor(self, index):
        accessors = self.json.get("accessors", [])
        if not isinstance(index, int) or index < 0 or index >= len(accessors):
            raise GltfError(f"{self.path}: accessor {index} does not exist")
        return accessors[index]

    def read(self, index):
        """Flat list of the accessor's components (Python ints / floats). Sparse accessors unsupported."""
        acc = self.accessor(index)
        if "sparse" in acc:
            raise GltfError(f"{self.path}: /accessors/{index} is sparse (not expected here)")
        code, size = COMPONENT[acc["componentType"]]
        nc = TYPE_COMPONENTS[acc["type"]]
        count = acc["count"]
        if "bufferView" not in acc:
            return [0] * (count * nc)
        view = self.json["bufferViews"][acc["bufferView"]]
        data = self.buffers[view["buffer"]]
        base = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        # Matrix columns of 1- and 2-byte types are padded to 4 bytes (glTF 3.6.2.4); FLOAT is never padded.
        if acc["type"].startswith("MAT") and size < 4:
            raise GltfError(f"{self.path}: /accessors/{index}: padded matrix layouts are not supported here")
        element = nc * size
        stride = view.get("byteStride", element)
        if base + (count - 1) * stride + element > view.get("byteOffset", 0) + view["byteLength"] and count > 0:
            raise GltfError(f"{self.path}: /accessors/{index} runs past the end of its bufferView")
        out = []
        if stride == element:
            out = list(struct.unpack_from(f"<{count * nc}{code}", data, base))
        else:
            for i in range(count):
                out.extend(struct.unpack_from(f"<{nc}{code}", data, base + i * stride))
        return out


def is_float32(x):
    """True when the JSON number x is finite and exactly representable as an IEEE 754 float32."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return False
    if not math.isfinite(x):
        return False
    try:
        return struct.unpack("<f", struct.pack("<f", x))[0] == x
    except OverflowError:
        return False


def tsk_extensions(asset_json, name="TSK_torque_skinning"):
    """[(node index, extension object)] for every node that carries the extension."""
    out = []
    for i, node in enumerate(asset_json.get("nodes", [])):
        ext = node.get("extensions", {}).get(name)
        if ext is not None:
            out.append((i, ext))
    return out
