# The add-on's data model, without bpy: what is kept on a Blender object between the glTF import and
# the glTF export, and the checks that decide whether the kept TSK_torque_skinning extension still
# fits the mesh being exported.
#
# The record is one JSON document (stored as a string custom property, so it survives a .blend save):
#   extension   the extension object as imported, with every accessor reference replaced by
#               {"$accessor": i} (i into `accessors`), every node reference by {"$node": NAME} (the Blender
#               name of the bone or object the glTF node became) and the skin reference by {"$skin": 0}
#   accessors   [{componentType, type, count, data}]: the referenced accessors' bytes (base64, tightly packed)
#   mesh        what the model was fitted to, in glTF space: positions (V x 3 float32), the triangles
#               (3 T uint32, global vertex numbers: vertex v of primitive p is offset(p) + v), the skin
#               influences (per vertex, joint number and weight), the primitives' vertex counts
#   skin        the skin's joints (Blender names, in skin order), inverse bind matrices, the joints' local
#               and world rest matrices (column-major 4 x 4, float64)
#   tracks      the torque tracks of the clips (KHR_animation_pointer channels whose pointer is this node's
#               `torque/value` or `torques/K/value`, which Blender's importer drops): per track the clip's
#               name and time range (of all its channels), the pointer's tail, the interpolation, and the
#               key times and values (float32, base64)
#
# Which properties of the extension are accessor or node references is layout version 1 or 2 of
# schemas/README.md (the TSK_torque_skinning spec). Properties this module does not know are dropped on
# import (with a warning): the spec's versioning rule makes every later addition optional, so the
# extension without them is still a valid (coarser or identical) model, whereas carrying them could
# carry stale indices.
import base64
import json

import numpy as np

EXTENSION = "TSK_torque_skinning"
RECORD_FORMAT = "tsk-blender-record"
RECORD_VERSION = 1
SUPPORTED_LAYOUTS = (1, 2)

# Layout version 1, as a tree: a leaf "accessor" / "node" / "nodes" / "skin" marks a reference, "value" a
# plain JSON value, a one-element list an array of objects laid out as its element. Every object may also hold "extras" (kept verbatim) and "extensions" (dropped: an
# unknown extension could hold references this module cannot renumber).
ACCESSOR, NODE, NODES, SKIN, VALUE = "accessor", "node", "nodes", "skin", "value"
LAYOUT_V1 = {
    "version": VALUE,
    "formulation": VALUE,
    "skin": SKIN,
    "torque": {"joint": NODE, "min": VALUE, "max": VALUE, "unit": VALUE, "value": VALUE},
    "features": {"terms": VALUE, "joints": NODES, "restRotations": VALUE},
    "blend": {"rotation": VALUE, "scaleShear": VALUE},
    "surface": {"vertexCount": VALUE, "weldMap": ACCESSOR, "representatives": ACCESSOR, "restPositions": ACCESSOR,
                "triangles": ACCESSOR},
    "poisson": {
        "freeVertices": ACCESSOR, "activeTriangles": ACCESSOR, "areas": ACCESSOR, "incidenceOffsets": ACCESSOR,
        "incidenceTriangles": ACCESSOR, "incidenceCorners": ACCESSOR,
        "factor": {"size": VALUE, "permutation": ACCESSOR, "columnPointers": ACCESSOR, "rowIndices": ACCESSOR,
                   "values": ACCESSOR},
    },
    "predictors": {
        "featureCount": VALUE, "restFrameInverses": ACCESSOR, "min": ACCESSOR, "max": ACCESSOR,
        "frames": {"nodes": NODES, "triangleFrames": ACCESSOR},
    },
}

# Layout version 2 (several torque channels): `torques` instead of `torque` and `blend`, each channel with
# its own triangles and delta predictors; no `predictors.max`.
LAYOUT_V2 = {k: v for k, v in LAYOUT_V1.items() if k not in ("torque", "blend")}
LAYOUT_V2["torques"] = [{"joint": NODE, "min": VALUE, "max": VALUE, "unit": VALUE, "value": VALUE,
                         "blend": {"rotation": VALUE, "scaleShear": VALUE}, "triangles": ACCESSOR, "predictors": ACCESSOR}]
LAYOUT_V2["predictors"] = {k: v for k, v in LAYOUT_V1["predictors"].items() if k != "max"}
LAYOUTS = {1: LAYOUT_V1, 2: LAYOUT_V2}

DTYPE = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
NORMALIZED_MAX = {5121: 255.0, 5123: 65535.0, 5120: 127.0, 5122: 32767.0}

# Tolerances of the export checks, relative to the diagonal of the imported bind positions' bounding box
# (lengths) or absolute (rotation/scale entries, weights). Blender's import/export round trip moves the
# sample arm's positions by ~3e-7 of its diagonal (float32 arithmetic in its axis conversions); an edit by
# an artist, a merge or a reorder moves them by far more.
POSITION_TOLERANCE = 1e-5
MATRIX_TOLERANCE = 1e-5
WEIGHT_TOLERANCE = 1e-5


class RecordError(Exception):
    """The extension cannot be kept or written back; the message says why, for the artist."""


def b64(array):
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def unb64(text, dtype, shape=None):
    a = np.frombuffer(base64.b64decode(text), dtype=dtype)
    return a.reshape(shape) if shape is not None else a


# --- import ----------------------------------------------------------------------------------------------


def replace_references(ext, accessor_bytes, node_name, warnings):
    """Copies `ext` (layout version 1 or 2) with its references replaced by placeholders.

    accessor_bytes(index) -> (componentType, type, count, bytes); node_name(index) -> Blender name.
    Unknown properties are dropped, with a line in `warnings`."""
    if not isinstance(ext, dict):
        raise RecordError(f"{EXTENSION} is not a JSON object")
    version = ext.get("version")
    if version not in SUPPORTED_LAYOUTS or isinstance(version, bool):
        raise RecordError(f"{EXTENSION} layout version {version!r} is not supported by this add-on "
                          f"(it knows versions {', '.join(map(str, SUPPORTED_LAYOUTS))})")
    accessors = []

    def accessor(i, where):
        if not isinstance(i, int) or i < 0:
            raise RecordError(f"{where}: accessor reference {i!r} is not an index")
        ctype, atype, count, data = accessor_bytes(i)
        accessors.append({"componentType": ctype, "type": atype, "count": count, "data": base64.b64encode(data).decode("ascii")})
        return {"$accessor": len(accessors) - 1}

    def node(i, where):
        if i == -1 and where.endswith("/frames/nodes"):
            return -1
        if not isinstance(i, int) or i < 0:
            raise RecordError(f"{where}: node reference {i!r} is not an index")
        return {"$node": node_name(i)}

    def walk(obj, layout, where):
        if not isinstance(obj, dict):
            raise RecordError(f"{where} is not a JSON object")
        out = {}
        for key, value in obj.items():
            kind = layout.get(key)
            here = f"{where}/{key}"
            if key == "extras":
                out[key] = value
            elif kind is None:
                warnings.append(f"{here}: property not in layout version {version}, not carried over")
            elif isinstance(kind, dict):
                out[key] = walk(value, kind, here)
            elif isinstance(kind, list):
                if not isinstance(value, list) or not value:
                    raise RecordError(f"{here} is not a non-empty array")
                out[key] = [walk(v, kind[0], f"{here}/{i}") for i, v in enumerate(value)]
            elif kind == ACCESSOR:
                out[key] = accessor(value, here)
            elif kind == NODE:
                out[key] = node(value, here)
            elif kind == NODES:
                if not isinstance(value, list):
                    raise RecordError(f"{here} is not an array")
                out[key] = [node(v, here) for v in value]
            elif kind == SKIN:
                out[key] = {"$skin": 0}
            else:
                out[key] = value
        return out

    return walk(ext, LAYOUTS[version], f"/extensions/{EXTENSION}"), accessors


POINTER_PREFIX = f"/extensions/{EXTENSION}/"


def pointer_tail(pointer, node_index, extension):
    """The tail ('torque/value' or 'torques/K/value') of a KHR_animation_pointer pointer to a torque value
    of node `node_index`'s extension object, None when the pointer is about something else; RecordError
    when it names a channel the extension does not have."""
    head = f"/nodes/{node_index}{POINTER_PREFIX}"
    if not isinstance(pointer, str) or not pointer.startswith(head):
        return None
    tail = pointer[len(head):]
    if extension.get("version") == 1 and tail == "torque/value":
        return tail
    parts = tail.split("/")
    if (extension.get("version") == 2 and len(parts) == 3 and parts[0] == "torques" and parts[2] == "value"
            and parts[1].isdigit() and int(parts[1]) < len(extension.get("torques", []))):
        return tail
    raise RecordError(f"pointer {pointer!r} names a torque channel that node {node_index}'s extension does not have")


def make_track(clip, clip_range, tail, interpolation, times, values):
    times = np.asarray(times, dtype="<f4")
    values = np.asarray(values, dtype="<f4")
    want = len(times) * (3 if interpolation == "CUBICSPLINE" else 1)
    if len(times) < 1 or len(values) != want or np.any(np.diff(times) <= 0):
        raise RecordError(f"clip '{clip}', torque channel {tail}: {len(times)} key times (strictly increasing) and "
                          f"{len(values)} values expected {want} ({interpolation})")
    return {"clip": clip, "clipRange": [float(clip_range[0]), float(clip_range[1])], "pointer": tail,
            "interpolation": interpolation, "times": b64(times), "values": b64(values)}


def make_record(extension, accessors, mesh, skin, source, tracks=()):
    return {
        "tracks": list(tracks),
        "format": RECORD_FORMAT,
        "formatVersion": RECORD_VERSION,
        "source": source,
        "extension": extension,
        "accessors": accessors,
        "mesh": mesh,
        "skin": skin,
    }


def triangles_of(indices, mode, offset, count):
    """Triangle corners (global numbers) of one primitive; strips and fans expanded as glTF defines them."""
    idx = np.arange(count, dtype=np.int64) if indices is None else np.asarray(indices, dtype=np.int64).ravel()
    if mode == 4:
        t = idx[: len(idx) // 3 * 3].reshape(-1, 3)
    elif mode == 5:
        t = np.array([(idx[i], idx[i + 1], idx[i + 2]) if i % 2 == 0 else (idx[i + 1], idx[i], idx[i + 2])
                      for i in range(len(idx) - 2)], dtype=np.int64).reshape(-1, 3)
    elif mode == 6:
        t = np.array([(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)], dtype=np.int64).reshape(-1, 3)
    else:
        t = np.zeros((0, 3), dtype=np.int64)
    return (t + offset).astype(np.uint32)


def influences_matrix(joint_arrays, weight_arrays, joint_count):
    """Dense V x J matrix of skin weights from the JOINTS_n / WEIGHTS_n arrays (already float weights)."""
    v = joint_arrays[0].shape[0] if joint_arrays else 0
    m = np.zeros((v, joint_count), dtype=np.float64)
    for j, w in zip(joint_arrays, weight_arrays):
        for c in range(j.shape[1]):
            np.add.at(m, (np.arange(v), j[:, c].astype(np.int64)), w[:, c])
    return m


def bbox_diagonal(points):
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) if len(points) else 0.0


# --- export ----------------------------------------------------------------------------------------------


def check_against(record, exported):
    """Compares what is being exported with what the model was fitted to. Returns a list of problems
    (empty when the extension may be written back). `exported` holds the same keys as record["mesh"] and
    record["skin"] but as numpy arrays: positions (V x 3), triangles (T x 3), weights (V x J, columns in
    `joints` order), joints (names), ibm, local, world (J x 16)."""
    problems = []
    mesh, skin = record["mesh"], record["skin"]
    v0 = mesh["vertexCount"]
    p0 = unb64(mesh["positions"], "<f4", (v0, 3)).astype(np.float64)
    diag = bbox_diagonal(p0) or 1.0
    p1 = exported["positions"]
    if p1.shape[0] != v0:
        problems.append(
            f"the mesh has {p1.shape[0]} vertices, the model was fitted to {v0}: vertices were merged, added or "
            "removed (import with 'Merge Vertices' off, and do not edit the mesh)")
        return problems
    dev = np.linalg.norm(p1 - p0, axis=1) / diag
    worst = int(np.argmax(dev)) if len(dev) else 0
    if len(dev) and dev[worst] > POSITION_TOLERANCE:
        moved = int(np.count_nonzero(dev > POSITION_TOLERANCE))
        problems.append(
            f"{moved} vertex position(s) differ from the fitted mesh (vertex {worst} by {dev[worst]:.3g} of the bounding-box "
            f"diagonal, tolerance {POSITION_TOLERANCE:g}): the vertex order changed or the mesh was edited")
    t0 = unb64(mesh["triangles"], "<u4").reshape(-1, 3)
    t1 = exported["triangles"]
    if not (t1.shape == t0.shape and np.array_equal(t1, t0)):
        weld = exported.get("weldMap")
        same = False
        if weld is not None:
            def welded(t):
                w = weld[t.astype(np.int64)]
                keep = (w[:, 0] != w[:, 1]) & (w[:, 1] != w[:, 2]) & (w[:, 0] != w[:, 2])
                return w[keep]
            a, b = welded(t0), welded(t1)
            same = a.shape == b.shape and np.array_equal(a, b)
        if not same:
            problems.append(f"the triangles differ from the fitted mesh's ({t1.shape[0]} exported, {t0.shape[0]} fitted, "
                            "or in another order): faces were edited")
    names0 = skin["joints"]
    names1 = list(exported["joints"])
    if names1 != names0:
        problems.append(f"the skin's joints are {names1}, the model was fitted with {names0} (in this order)")
        return problems
    w0 = influences_matrix([unb64(mesh["influenceJoints"], "<u2", (v0, -1))],
                           [unb64(mesh["influenceWeights"], "<f4", (v0, -1)).astype(np.float64)], len(names0))
    w1 = exported["weights"]
    # The model skins with the weights divided by their sum (spec, Evaluation step 2): compare those.
    w0 = w0 / np.where(w0.sum(axis=1, keepdims=True) > 0, w0.sum(axis=1, keepdims=True), 1.0)
    if w1.shape == w0.shape:
        w1 = w1 / np.where(w1.sum(axis=1, keepdims=True) > 0, w1.sum(axis=1, keepdims=True), 1.0)
    wdev = np.abs(w1 - w0).max(axis=1) if w1.shape == w0.shape else None
    if wdev is None or wdev.max() > WEIGHT_TOLERANCE:
        which = int(np.argmax(wdev)) if wdev is not None else 0
        problems.append(f"the skin weights differ from the fitted mesh's (vertex {which}"
                        + (f" by {wdev[which]:.3g}" if wdev is not None else "") + "): weights were painted or normalised")
    j = len(names0)
    for key, what in (("local", "local rest transform"), ("world", "world rest transform"), ("ibm", "inverse bind matrix")):
        m0 = unb64(skin[key], "<f8", (j, 16))
        m1 = exported[key]
        # 3 x 3 part absolute, translation relative to the mesh's size.
        for i in range(j):
            a, b = m0[i].reshape(4, 4), m1[i].reshape(4, 4)  # column-major: row r of the reshape is column r
            rot = np.abs(a[:3, :3] - b[:3, :3]).max()
            tra = np.linalg.norm(a[3, :3] - b[3, :3]) / diag
            if rot > MATRIX_TOLERANCE or tra > POSITION_TOLERANCE:
                problems.append(f"joint '{names0[i]}': its {what} changed (rotation/scale by {rot:.3g}, translation by "
                                f"{tra:.3g} of the diagonal): the rest pose was edited")
    return problems


def resolve(extension, accessor_object, node_object, skin_object):
    """The stored extension with its placeholders replaced by the exporter's objects."""
    def walk(v):
        if isinstance(v, dict):
            if set(v) == {"$accessor"}:
                return accessor_object(v["$accessor"])
            if set(v) == {"$node"}:
                return node_object(v["$node"])
            if set(v) == {"$skin"}:
                return skin_object()
            return {k: walk(x) for k, x in v.items()}
        if isinstance(v, list):
            return [walk(x) for x in v]
        return v
    return walk(extension)


def dumps(record):
    return json.dumps(record, separators=(",", ":"))


def loads(text):
    r = json.loads(text)
    if not isinstance(r, dict) or r.get("format") != RECORD_FORMAT:
        raise RecordError("the object's TSK_torque_skinning property is not a record of this add-on")
    if r.get("formatVersion") != RECORD_VERSION:
        raise RecordError(f"record format version {r.get('formatVersion')!r} is not supported (this add-on writes {RECORD_VERSION})")
    return r
