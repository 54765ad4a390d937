# TSK_torque_skinning for Blender's glTF 2.0 importer/exporter (io_scene_gltf2, Blender 3.4+).
#
# Import: the extension on a skinned mesh node, and the bytes of every accessor it references, are kept on
# the Blender mesh object as the string custom property "TSK_torque_skinning" (a JSON record, see
# record.py), together with what the model was fitted to (positions, triangles, skin weights, the joints'
# rest transforms). It is saved with the .blend file.
# Export: the record is checked against the mesh and skin being exported (vertex count and order, positions,
# triangles, skin joints and their order, weights, rest transforms, inverse bind matrices). When they match,
# the extension is written back on the exported node with fresh accessors and bufferViews and with its
# node/skin references renumbered; when they do not, the export fails with a message saying what changed
# (or, with the scene setting "On mismatch: drop", the extension is left out and an error is logged).
#
# Torque tracks (issue 17): Blender's importer drops KHR_animation_pointer channels. Those that animate
# this node's torque values are kept in the record (key times and values, the clip's name and time range)
# and written back, when the extension is, into the exported clip of the same name (or a clip of their
# own when Blender exports none by that name), with the pointer naming the node's new index and
# KHR_animation_pointer in extensionsUsed. A clip Blender exports over another time range than the
# imported one's (frame range or keys edited) fails the export, as a mesh mismatch does.
#
# Hooks: the glTF add-on calls the hooks of every enabled add-on module that defines
# glTF2ImportUserExtension / glTF2ExportUserExtension, and swallows their exceptions (it prints one line).
# The hooks here catch everything themselves, log it with a traceback, and the export's post-export
# callback (which the glTF add-on does not guard) raises, so that the export fails visibly.
bl_info = {
    "name": "TSK_torque_skinning glTF extension",
    "author": "torqueskin project",
    "version": (1, 0, 0),
    "blender": (3, 4, 0),
    "location": "File > Import/Export > glTF 2.0",
    "description": "Keeps the TSK_torque_skinning extension (torque-integrated skinning) through glTF import and export",
    "category": "Import-Export",
}

import sys
import traceback
import warnings


def _numpy_bool_shim():
    """Debian 12's Blender 3.4 runs on the system numpy 1.24, which removed the alias numpy.bool that the
    stock glTF importer still uses (io_scene_gltf2/blender/imp/gltf2_blender_mesh.py). Define it when it
    is missing (numpy >= 2 has it again)."""
    try:
        import numpy
    except ImportError:
        return
    if "bool" not in numpy.__dict__:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            numpy.bool = bool


_numpy_bool_shim()

import numpy as np  # noqa: E402

if "bpy" in sys.modules:
    import bpy  # noqa: E402
    from bpy.props import EnumProperty  # noqa: E402

from . import record as rec  # noqa: E402

PROPERTY = rec.EXTENSION  # custom property name on the Blender object
_STATE = "tsk_torque_skinning_state"  # key in the exporter's export_settings


def log(level, message):
    print(f"{rec.EXTENSION}: {level}: {message}", file=sys.stderr, flush=True)


# --- numeric helpers (glTF space, column-major 4 x 4 as numpy 4 x 4 arrays M with M @ p) -----------------


def _trs_matrix(matrix, translation, rotation, scale):
    if matrix is not None and len(matrix) == 16:
        return np.array(matrix, dtype=np.float64).reshape(4, 4).T
    t = np.array(translation if translation is not None else [0, 0, 0], dtype=np.float64)
    x, y, z, w = (rotation if rotation is not None else [0, 0, 0, 1])
    s = np.array(scale if scale is not None else [1, 1, 1], dtype=np.float64)
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ], dtype=np.float64)
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m


def _column_major(ms):
    return np.array([m.T.ravel() for m in ms], dtype=np.float64)


def _as_float(array, component_type, normalized):
    a = np.asarray(array)
    if normalized and component_type in rec.NORMALIZED_MAX:
        return a.astype(np.float64) / rec.NORMALIZED_MAX[component_type]
    return a.astype(np.float64)


# --- import ----------------------------------------------------------------------------------------------


class glTF2ImportUserExtension:
    def __init__(self):
        self.done = set()

    def gather_import_scene_after_nodes_hook(self, gltf_scene, blender_scene, gltf):
        try:
            self._keep_all(gltf)
        except Exception:  # the glTF add-on would swallow it
            log("ERROR", "import hook failed, the extension was not kept:\n" + traceback.format_exc())

    def _keep_all(self, gltf):
        for vnode in gltf.vnodes.values():
            idx = getattr(vnode, "mesh_node_idx", None)
            if idx is None or idx in self.done:
                continue
            pynode = gltf.data.nodes[idx]
            ext = (pynode.extensions or {}).get(rec.EXTENSION)
            if ext is None:
                continue
            self.done.add(idx)
            obj = vnode.blender_object
            name = pynode.name or f"node {idx}"
            try:
                text, notes = _capture(gltf, idx, pynode, ext)
            except rec.RecordError as e:
                log("ERROR", f"node '{name}': the extension was not kept: {e}")
                continue
            for n in notes:
                log("WARNING", f"node '{name}': {n}")
            obj[PROPERTY] = text
            v = len(obj.data.vertices) if obj.type == "MESH" else -1
            fitted = rec.loads(text)["mesh"]["vertexCount"]
            if v != fitted:
                log("WARNING", f"object '{obj.name}': the mesh has {v} vertices after import, the model was fitted to "
                    f"{fitted} glTF vertices (was 'Merge Vertices' on?): the extension is kept, but exporting it will be refused")
            else:
                tracks = rec.loads(text)["tracks"]
                clips = f" in clips {', '.join(sorted(set(t['clip'] for t in tracks)))}" if tracks else ""
                log("INFO", f"object '{obj.name}': extension kept ({len(text)} bytes of record), with {len(tracks)} torque "
                    f"track(s){clips} (Blender's importer drops them; the add-on writes them back)")


def _node_name(gltf, i):
    from io_scene_gltf2.blender.imp.gltf2_blender_vnode import VNode
    if i >= len(gltf.data.nodes):
        raise rec.RecordError(f"node reference {i} is out of range")
    vn = gltf.vnodes.get(i)
    if vn is None:
        raise rec.RecordError(f"node {i} was not imported")
    if vn.type == VNode.Bone:
        return vn.blender_bone_name
    if vn.blender_object is not None:
        return vn.blender_object.name
    raise rec.RecordError(f"node {i} has no Blender counterpart")


def _accessor_bytes(gltf, i):
    from io_scene_gltf2.io.imp.gltf2_io_binary import BinaryData
    if i >= len(gltf.data.accessors):
        raise rec.RecordError(f"accessor {i} does not exist")
    a = gltf.data.accessors[i]
    if a.sparse is not None or a.buffer_view is None:
        raise rec.RecordError(f"accessor {i} is sparse or has no bufferView")
    if a.component_type not in rec.DTYPE or a.type not in rec.COMPONENTS:
        raise rec.RecordError(f"accessor {i} has componentType {a.component_type} / type {a.type}")
    size = np.dtype(rec.DTYPE[a.component_type]).itemsize * rec.COMPONENTS[a.type]
    bv = gltf.data.buffer_views[a.buffer_view]
    if bv.byte_stride not in (None, size):
        raise rec.RecordError(f"accessor {i}: its bufferView has a byteStride")
    data = BinaryData.get_buffer_view(gltf, a.buffer_view)
    off = a.byte_offset or 0
    raw = bytes(data[off:off + a.count * size])
    if len(raw) != a.count * size:
        raise rec.RecordError(f"accessor {i} runs past its bufferView")
    return int(a.component_type), a.type, int(a.count), raw


def _decode(gltf, i):
    from io_scene_gltf2.io.imp.gltf2_io_binary import BinaryData
    a = gltf.data.accessors[i]
    return _as_float(BinaryData.decode_accessor(gltf, i), a.component_type, a.normalized)


def _tracks(gltf, idx, ext):
    """The torque tracks of node idx's extension in the imported clips (see record.py, tracks)."""
    tracks = []
    for a, anim in enumerate(gltf.data.animations or []):
        name = anim.name or f"animation_{a}"
        times = [_decode(gltf, s.input).ravel() for s in anim.samplers or []]
        clip_range = (min(float(t[0]) for t in times if len(t)), max(float(t[-1]) for t in times if len(t))) if times else (0.0, 0.0)
        for c, ch in enumerate(anim.channels or []):
            target = ch.target
            if target is None or target.path != "pointer":
                continue
            pointer = ((target.extensions or {}).get("KHR_animation_pointer") or {}).get("pointer")
            try:
                tail = rec.pointer_tail(pointer, idx, ext)
            except rec.RecordError as e:
                raise rec.RecordError(f"clip '{name}', channel {c}: {e}")
            if tail is None:
                continue
            sampler = anim.samplers[ch.sampler]
            tracks.append(rec.make_track(name, clip_range, tail, sampler.interpolation or "LINEAR",
                                         _decode(gltf, sampler.input).ravel(), _decode(gltf, sampler.output).ravel()))
    return tracks


def _capture(gltf, idx, pynode, ext):
    notes = []
    extension, accessors = rec.replace_references(ext, lambda i: _accessor_bytes(gltf, i), lambda i: _node_name(gltf, i), notes)
    tracks = _tracks(gltf, idx, ext)
    if pynode.mesh is None or pynode.skin is None:
        raise rec.RecordError("the node has no mesh or no skin")
    if ext.get("skin") != pynode.skin:
        raise rec.RecordError(f"the extension's skin {ext.get('skin')} is not the node's skin {pynode.skin}")
    mesh = gltf.data.meshes[pynode.mesh]
    positions, triangles, joints, weights, counts = [], [], [], [], []
    offset = 0
    for p, prim in enumerate(mesh.primitives):
        if prim.extensions and "KHR_draco_mesh_compression" in prim.extensions:
            raise rec.RecordError("Draco-compressed primitives are not supported (Draco reorders vertices)")
        pos = _decode(gltf, prim.attributes["POSITION"])
        n = pos.shape[0]
        positions.append(pos)
        counts.append(n)
        ind = None if prim.indices is None else _decode(gltf, prim.indices).astype(np.int64)
        triangles.append(rec.triangles_of(ind, 4 if prim.mode is None else prim.mode, offset, n))
        js, ws = [], []
        s = 0
        while f"JOINTS_{s}" in prim.attributes and f"WEIGHTS_{s}" in prim.attributes:
            js.append(_decode(gltf, prim.attributes[f"JOINTS_{s}"]).astype(np.uint16))
            ws.append(_decode(gltf, prim.attributes[f"WEIGHTS_{s}"]).astype(np.float32))
            s += 1
        joints.append(np.concatenate(js, axis=1) if js else np.zeros((n, 0), np.uint16))
        weights.append(np.concatenate(ws, axis=1) if ws else np.zeros((n, 0), np.float32))
        offset += n
    k = max(j.shape[1] for j in joints)
    joints = [np.pad(j, ((0, 0), (0, k - j.shape[1]))) for j in joints]
    weights = [np.pad(w, ((0, 0), (0, k - w.shape[1]))) for w in weights]
    pos = np.concatenate(positions).astype(np.float32)
    skin = gltf.data.skins[pynode.skin]
    jn = len(skin.joints)
    ibm = (_decode(gltf, skin.inverse_bind_matrices).reshape(jn, 16) if skin.inverse_bind_matrices is not None
           else np.tile(np.eye(4).ravel(), (jn, 1)))
    nodes = gltf.data.nodes
    parent = {}
    for i, nd in enumerate(nodes):
        for c in nd.children or []:
            parent[c] = i
    local = [_trs_matrix(n.matrix, n.translation, n.rotation, n.scale) for n in nodes]

    def world(i):
        m = local[i]
        while i in parent:
            i = parent[i]
            m = local[i] @ m
        return m

    mesh_rec = {
        "vertexCount": int(pos.shape[0]),
        "primitiveVertexCounts": counts,
        "positions": rec.b64(pos),
        "triangles": rec.b64(np.concatenate(triangles).astype(np.uint32)),
        "influenceJoints": rec.b64(np.concatenate(joints).astype(np.uint16)),
        "influenceWeights": rec.b64(np.concatenate(weights).astype(np.float32)),
    }
    def trs(n):
        return {"matrix": list(n.matrix) if n.matrix is not None and len(n.matrix) == 16 else None,
                "translation": list(n.translation) if n.translation is not None else None,
                "rotation": list(n.rotation) if n.rotation is not None else None,
                "scale": list(n.scale) if n.scale is not None else None}

    skin_rec = {
        "joints": [_node_name(gltf, j) for j in skin.joints],
        "trs": [trs(nodes[j]) for j in skin.joints],
        "ibm": rec.b64(ibm.astype(np.float64)),
        "local": rec.b64(_column_major([local[j] for j in skin.joints])),
        "world": rec.b64(_column_major([world(j) for j in skin.joints])),
    }
    import os
    source = {"file": os.path.basename(getattr(gltf, "filename", "") or ""), "node": pynode.name,
              "generator": getattr(gltf.data.asset, "generator", None)}
    return rec.dumps(rec.make_record(extension, accessors, mesh_rec, skin_rec, source, tracks)), notes


# --- export ----------------------------------------------------------------------------------------------


def _state(export_settings):
    return export_settings.setdefault(_STATE, {"pending": [], "errors": [], "written": [], "pointers": []})


def _fail_on_mismatch():
    try:
        return bpy.context.scene.tsk_torque_skinning_on_mismatch != "DROP"
    except Exception:
        return True


def _exported_array(accessor):
    """The data of an accessor the exporter built (its bufferView is still a BinaryData)."""
    dtype = rec.DTYPE[int(accessor.component_type)]
    n = rec.COMPONENTS[accessor.type]
    a = np.frombuffer(accessor.buffer_view.data, dtype=dtype, count=accessor.count * n, offset=accessor.byte_offset or 0)
    return _as_float(a.reshape(accessor.count, n), int(accessor.component_type), accessor.normalized)


class glTF2ExportUserExtension:
    def __init__(self):
        from io_scene_gltf2.io.com.gltf2_io_extensions import Extension
        self.Extension = Extension

    def gather_node_hook(self, node, blender_object, export_settings):
        try:
            if blender_object is None or PROPERTY not in blender_object.keys():
                return
            # With "Custom Properties" on, the record would be exported as the node's extras: not wanted.
            if isinstance(node.extras, dict) and PROPERTY in node.extras:
                del node.extras[PROPERTY]
                if not node.extras:
                    node.extras = None
            _state(export_settings)["pending"].append((node, blender_object.name, str(blender_object[PROPERTY])))
        except Exception:
            _state(export_settings)["errors"].append(f"object '{getattr(blender_object, 'name', '?')}': export hook failed:\n"
                                                     + traceback.format_exc())

    def gather_gltf_hook(self, active_scene_idx, scenes, animations, export_settings):
        state = _state(export_settings)
        for node, obj_name, text in state["pending"]:
            try:
                problems = self._write_back(node, text, scenes, export_settings)
            except rec.RecordError as e:
                problems = [str(e)]
            except Exception:
                problems = ["export hook failed:\n" + traceback.format_exc()]
            if not problems:
                try:
                    problems = self._write_tracks(node, rec.loads(text), animations, state)
                except Exception:
                    problems = ["writing the torque tracks failed:\n" + traceback.format_exc()]
                if problems:  # the extension without its tracks would silently lose them: take it out again
                    del node.extensions[rec.EXTENSION]
            if problems:
                state["errors"].append(f"object '{obj_name}': not writing {rec.EXTENSION} back: " + "; ".join(problems))
            else:
                state["written"].append(obj_name)
                log("INFO", f"object '{obj_name}': extension written back on node '{node.name}'")

    def _write_tracks(self, node, record, animations, state):
        """Adds the record's torque tracks to the exported clips; the pointers get the node's index in
        gather_gltf_extensions_hook, once the exporter has numbered the nodes."""
        from io_scene_gltf2.io.com import gltf2_io
        from io_scene_gltf2.io.exp.gltf2_io_binary_data import BinaryData
        tracks = record.get("tracks", [])
        if not tracks:
            return []
        try:
            fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
        except Exception:
            fps = 24.0
        by_name = {a.name: a for a in animations}
        problems, added = [], []
        for t in tracks:
            anim = by_name.get(t["clip"])
            if anim is None:
                anim = gltf2_io.Animation(channels=[], extensions=None, extras=None, name=t["clip"], samplers=[])
                animations.append(anim)
                by_name[t["clip"]] = anim
            elif anim.samplers:
                inputs = [s.input for s in anim.samplers if getattr(s.input, "min", None) and getattr(s.input, "max", None)]
                lo, hi = min(i.min[0] for i in inputs), max(i.max[0] for i in inputs)
                want = t["clipRange"]
                if abs(lo - want[0]) > 0.5 / fps or abs(hi - want[1]) > 0.5 / fps:
                    problems.append(f"clip '{t['clip']}' is exported over [{lo:g}, {hi:g}] s, its torque track was made for "
                                    f"[{want[0]:g}, {want[1]:g}] s (frame range or keys edited)")
                    continue
            times = rec.unb64(t["times"], "<f4")
            values = rec.unb64(t["values"], "<f4")

            def accessor(a, bounds):
                return gltf2_io.Accessor(
                    buffer_view=BinaryData(np.ascontiguousarray(a).tobytes()), byte_offset=None, component_type=5126,
                    count=int(len(a)), extensions=None, extras=None, max=[float(a.max())] if bounds else None,
                    min=[float(a.min())] if bounds else None, name=None, normalized=None, sparse=None, type="SCALAR")

            anim.samplers.append(gltf2_io.AnimationSampler(extensions=None, extras=None, input=accessor(times, True),
                                                           interpolation=t["interpolation"], output=accessor(values, False)))
            payload = {"pointer": None}  # filled in gather_gltf_extensions_hook
            target = gltf2_io.AnimationChannelTarget(
                extensions={"KHR_animation_pointer": self.Extension("KHR_animation_pointer", payload, required=False)},
                extras=None, node=None, path="pointer")
            anim.channels.append(gltf2_io.AnimationChannel(extensions=None, extras=None, sampler=len(anim.samplers) - 1, target=target))
            added.append((node, payload, t["pointer"], t["clip"]))
        if problems:
            # Nothing half-written: take the tracks added for this node out again.
            for _, payload, _, clip in added:
                anim = by_name[clip]
                anim.channels = [c for c in anim.channels
                                 if not (c.target.extensions and c.target.extensions.get("KHR_animation_pointer")
                                         and c.target.extensions["KHR_animation_pointer"].extension is payload)]
            return problems
        state["pointers"].extend(added)
        return []

    def gather_gltf_extensions_hook(self, gltf2_plan, export_settings):
        state = _state(export_settings)
        for node, payload, tail, clip in state["pointers"]:
            index = next((i for i, n in enumerate(gltf2_plan.nodes or []) if n is node), None)
            if index is None:
                state["errors"].append(f"clip '{clip}': the node carrying {rec.EXTENSION} was not exported, its torque track cannot point at it")
                continue
            payload["pointer"] = f"/nodes/{index}{rec.POINTER_PREFIX}{tail}"
        if state["pointers"]:
            log("INFO", f"{len(state['pointers'])} torque track(s) written back")

    def _write_back(self, node, text, scenes, export_settings):
        from io_scene_gltf2.io.com import gltf2_io
        from io_scene_gltf2.io.exp.gltf2_io_binary_data import BinaryData
        record = rec.loads(text)
        if export_settings.get("gltf_draco_mesh_compression"):
            return ["Draco mesh compression is on, and Draco reorders vertices (turn it off)"]
        if node.mesh is None or node.skin is None:
            return ["the exported node has no mesh or no skin (export the armature and its modifier with the mesh)"]
        # Mesh as exported: positions, triangles, weights, in the exporter's primitive order.
        skin = node.skin
        joint_names = [j.name for j in skin.joints]
        positions, triangles, weights = [], [], []
        offset = 0
        for prim in node.mesh.primitives:
            if prim.extensions and "KHR_draco_mesh_compression" in prim.extensions:
                return ["a primitive is Draco-compressed"]
            pos = _exported_array(prim.attributes["POSITION"])
            n = pos.shape[0]
            positions.append(pos)
            ind = None if prim.indices is None else _exported_array(prim.indices).astype(np.int64)
            triangles.append(rec.triangles_of(ind, 4 if prim.mode is None else prim.mode, offset, n))
            js, ws = [], []
            s = 0
            while f"JOINTS_{s}" in prim.attributes and f"WEIGHTS_{s}" in prim.attributes:
                js.append(_exported_array(prim.attributes[f"JOINTS_{s}"]).astype(np.int64))
                ws.append(_exported_array(prim.attributes[f"WEIGHTS_{s}"]))
                s += 1
            weights.append(rec.influences_matrix(js, ws, len(joint_names)) if js else np.zeros((n, len(joint_names))))
            offset += n
        ibm = (_exported_array(skin.inverse_bind_matrices).reshape(-1, 16) if skin.inverse_bind_matrices is not None
               else np.tile(np.eye(4).ravel(), (len(joint_names), 1)))
        # Node tree as exported (still objects, not yet indices): local and world matrices.
        local, world, by_name = {}, {}, {}

        def visit(n, parent_world):
            m = _trs_matrix(n.matrix, n.translation, n.rotation, n.scale)
            local[id(n)] = m
            world[id(n)] = parent_world @ m
            if n.name is not None:
                by_name.setdefault(n.name, n)
            for c in n.children or []:
                if isinstance(c, gltf2_io.Node):
                    visit(c, world[id(n)])

        for sc in scenes:
            for n in sc.nodes or []:
                if isinstance(n, gltf2_io.Node):
                    visit(n, np.eye(4))
        missing = [j.name for j in skin.joints if id(j) not in local]
        if missing:
            return [f"joints {missing} are not in the exported scene"]
        exported = {
            "positions": np.concatenate(positions) if positions else np.zeros((0, 3)),
            "triangles": np.concatenate(triangles) if triangles else np.zeros((0, 3), np.uint32),
            "weights": np.concatenate(weights) if weights else np.zeros((0, len(joint_names))),
            "joints": joint_names,
            "ibm": ibm,
            "local": _column_major([local[id(j)] for j in skin.joints]),
            "world": _column_major([world[id(j)] for j in skin.joints]),
        }
        weld = _weld_map(record)
        if weld is not None:
            exported["weldMap"] = weld
        problems = rec.check_against(record, exported)
        if problems:
            return problems
        self._restore_fitted(node, record, exported, gltf2_io, BinaryData)
        # Everything matches: fresh accessors (one per stored accessor), renumbered references.
        made = {}

        def accessor_object(i):
            if i not in made:
                a = record["accessors"][i]
                import base64
                made[i] = gltf2_io.Accessor(
                    buffer_view=BinaryData(base64.b64decode(a["data"])), byte_offset=None,
                    component_type=int(a["componentType"]), count=int(a["count"]), extensions=None, extras=None,
                    max=None, min=None, name=None, normalized=None, sparse=None, type=a["type"])
            return made[i]

        joints_by_name = {j.name: j for j in skin.joints}

        def node_object(name):
            n = joints_by_name.get(name) or by_name.get(name)
            if n is None:
                raise rec.RecordError(f"the extension references '{name}', which is not an exported node (renamed or not exported?)")
            return n

        extension = rec.resolve(record["extension"], accessor_object, node_object, lambda: skin)
        if node.extensions is None:
            node.extensions = {}
        node.extensions[rec.EXTENSION] = self.Extension(rec.EXTENSION, extension, required=False)
        return []


    @staticmethod
    def _restore_fitted(node, record, exported, gltf2_io, BinaryData):
        """The checks passed: what differs is Blender's float32 rounding (its axis conversions and matrix
        products). Put back the fitted values, bit for bit, so that round trips do not drift: the bind
        positions, the joints' rest transforms, the inverse bind matrices."""
        mesh, skin = record["mesh"], record["skin"]
        v = mesh["vertexCount"]
        p0 = rec.unb64(mesh["positions"], "<f4", (v, 3))
        diag = rec.bbox_diagonal(p0.astype(np.float64)) or 1.0
        drift = float(np.linalg.norm(exported["positions"] - p0, axis=1).max() / diag) if v else 0.0
        offset = 0
        for prim in node.mesh.primitives:
            old = prim.attributes["POSITION"]
            part = np.ascontiguousarray(p0[offset:offset + old.count])
            prim.attributes["POSITION"] = gltf2_io.Accessor(
                buffer_view=BinaryData(part.tobytes(), old.buffer_view.bufferViewTarget), byte_offset=None,
                component_type=old.component_type, count=old.count, extensions=None, extras=None,
                max=[float(x) for x in part.max(axis=0)], min=[float(x) for x in part.min(axis=0)],
                name=old.name, normalized=None, sparse=None, type=old.type)
            offset += old.count
        if "trs" in skin:
            for joint, t in zip(node.skin.joints, skin["trs"]):
                joint.matrix, joint.translation, joint.rotation, joint.scale = t["matrix"], t["translation"], t["rotation"], t["scale"]
        if node.skin.inverse_bind_matrices is not None:
            old = node.skin.inverse_bind_matrices
            ibm = rec.unb64(skin["ibm"], "<f8").astype("<f4")
            node.skin.inverse_bind_matrices = gltf2_io.Accessor(
                buffer_view=BinaryData(ibm.tobytes(), old.buffer_view.bufferViewTarget), byte_offset=None,
                component_type=old.component_type, count=old.count, extensions=None, extras=None, max=None,
                min=None, name=old.name, normalized=None, sparse=None, type=old.type)
        log("INFO", f"node '{node.name}': Blender moved the bind positions by at most {drift:.3g} of the bounding-box "
            "diagonal; the fitted positions, joint rest transforms and inverse bind matrices were put back")


def _weld_map(record):
    ref = record["extension"].get("surface", {}).get("weldMap")
    if not isinstance(ref, dict) or "$accessor" not in ref:
        return None
    a = record["accessors"][ref["$accessor"]]
    return rec.unb64(a["data"], "<u4").astype(np.int64)


def glTF2_post_export_callback(export_settings):
    """Runs after gathering and before the file is written; the glTF add-on does not catch its exceptions,
    so raising here stops the export with the message."""
    state = export_settings.get(_STATE)
    if not state or not state["errors"]:
        return
    for e in state["errors"]:
        log("ERROR", e)
    if _fail_on_mismatch():
        raise RuntimeError(f"{rec.EXTENSION}: export refused, nothing written: " + " | ".join(state["errors"])
                           + " (set 'On mismatch' to 'Drop the extension' in the exporter's "
                           + f"{rec.EXTENSION} panel to export without it)")
    log("ERROR", "exporting WITHOUT the extension ('On mismatch' is 'Drop the extension')")


# --- registration ------------------------------------------------------------------------------------------

if "bpy" in sys.modules:
    class TSK_PT_export(bpy.types.Panel):
        bl_space_type = "FILE_BROWSER"
        bl_region_type = "TOOL_PROPS"
        bl_label = rec.EXTENSION
        bl_parent_id = "GLTF_PT_export_user_extensions"
        bl_options = {"DEFAULT_CLOSED"}

        @classmethod
        def poll(cls, context):
            op = context.space_data.active_operator
            return op is not None and op.bl_idname == "EXPORT_SCENE_OT_gltf"

        def draw(self, context):
            self.layout.use_property_split = True
            self.layout.prop(context.scene, "tsk_torque_skinning_on_mismatch")


def register():
    _numpy_bool_shim()
    bpy.types.Scene.tsk_torque_skinning_on_mismatch = EnumProperty(
        name="On mismatch",
        description=("What to do when the mesh, vertex order or skin no longer match the kept "
                     f"{rec.EXTENSION} model"),
        items=(("FAIL", "Fail the export", "Refuse to export, with a message saying what changed"),
               ("DROP", "Drop the extension", "Export without the extension and log an error")),
        default="FAIL")
    try:
        bpy.utils.register_class(TSK_PT_export)
    except Exception as e:  # the glTF add-on's panel is missing: the hooks work without the panel
        log("WARNING", f"exporter panel not registered: {e}")


def unregister():
    try:
        bpy.utils.unregister_class(TSK_PT_export)
    except Exception:
        pass
    del bpy.types.Scene.tsk_torque_skinning_on_mismatch
