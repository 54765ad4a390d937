# Blender side of tests/cli/blender_roundtrip.sh. Run as
#   blender -b --factory-startup --python blender_roundtrip.py -- ADDON_DIR|none STEP ARGS...
# ADDON_DIR is the folder holding the add-on package (tools/blender), enabled the way Blender enables any
# add-on (addon_utils.enable); "zip:FILE.zip" installs and enables a zip of it through Preferences'
# operators (into $BLENDER_USER_SCRIPTS); "none" runs the stock glTF add-on alone. An OUT ending in .gltf
# is exported as .gltf + .bin. Steps:
#   import IN.glb OUT.blend [merge]   import (optionally with "Merge Vertices"), save the .blend
#   export IN.blend OUT.glb           open the .blend, export a .glb
#   edit IN.blend OUT.blend           open the .blend, move one vertex of the mesh by 1% of its size, save
#   rename-bone IN.blend OUT.blend OLD NEW
#                                     open the .blend, rename a bone (Blender renames its vertex group), save
#   retime IN.glb OUT.glb             import, play every action twice as slowly (keyframes and handles at
#                                     twice their frame), export
#   roundtrip IN.glb OUT.glb [merge] [drop]
#                                     import and export in one process ("drop": the add-on's "On mismatch"
#                                     scene setting set to "Drop the extension")
# Exit status 0 on success, 3 when the export raised (its message is printed as "EXPORT FAILED: ..."),
# 1 on any other failure.
import os
import sys
import traceback

import bpy
import addon_utils

try:
    import numpy  # noqa: F401  (the glTF add-on needs it; Debian's blender package does not pull it in)
except ImportError:
    print("FAIL: Blender's Python has no numpy (Debian: apt-get install python3-numpy)", file=sys.stderr)
    sys.stdout.flush()
    os._exit(1)

ADDON = "tsk_torque_skinning"


def main(argv):
    addon_dir, step, args = argv[0], argv[1], argv[2:]
    if addon_dir.startswith("zip:"):
        # Installed the way a user does (Preferences > Add-ons > Install): into BLENDER_USER_SCRIPTS.
        bpy.ops.preferences.addon_install(filepath=addon_dir[4:])
        bpy.ops.preferences.addon_enable(module=ADDON)
        addon_dir = "installed"
    elif addon_dir != "none":
        sys.path.insert(0, os.path.abspath(addon_dir))
        addon_utils.enable(ADDON, default_set=True, handle_error=None)
        if ADDON not in bpy.context.preferences.addons:
            print(f"FAIL: add-on {ADDON} from {addon_dir} could not be enabled", file=sys.stderr)
            return 1
    else:
        # The stock importer needs numpy.bool on Debian's numpy 1.24 even without our add-on.
        import numpy
        if "bool" not in numpy.__dict__:
            numpy.bool = bool

    def do_import(path, merge):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        if addon_dir != "none":  # read_factory_settings resets the preferences: enable again
            addon_utils.enable(ADDON, default_set=True, handle_error=None)
            if ADDON not in bpy.context.preferences.addons:
                raise RuntimeError(f"add-on {ADDON} is not enabled after read_factory_settings")
        bpy.ops.import_scene.gltf(filepath=path, merge_vertices=merge)

    def do_export(path):
        try:
            bpy.ops.export_scene.gltf(filepath=path, export_format="GLTF_SEPARATE" if path.endswith(".gltf") else "GLB")
        except RuntimeError as e:
            print("EXPORT FAILED: " + " ".join(str(e).split()), file=sys.stderr)
            return 3
        return 0

    def do_open(path):
        bpy.ops.wm.open_mainfile(filepath=path)
        if addon_dir != "none":
            addon_utils.enable(ADDON, default_set=True, handle_error=None)

    merge = "merge" in args[2:]
    if step == "import":
        do_import(args[0], merge)
        bpy.ops.wm.save_as_mainfile(filepath=args[1])
        return 0
    if step == "export":
        do_open(args[0])
        return do_export(args[1])
    if step == "roundtrip":
        do_import(args[0], merge)
        if "drop" in args[2:]:
            bpy.context.scene.tsk_torque_skinning_on_mismatch = "DROP"
        return do_export(args[1])
    if step == "retime":
        do_import(args[0], False)
        for action in bpy.data.actions:
            for fc in action.fcurves:
                for k in fc.keyframe_points:
                    k.co.x *= 2
                    k.handle_left.x *= 2
                    k.handle_right.x *= 2
                fc.update()
        return do_export(args[1])
    if step == "edit":
        do_open(args[0])
        meshes = [o for o in bpy.data.objects if o.type == "MESH"]
        me = meshes[0].data
        size = max(meshes[0].dimensions) or 1.0
        me.vertices[len(me.vertices) // 2].co.x += 0.01 * size
        me.update()
        bpy.ops.wm.save_as_mainfile(filepath=args[1])
        return 0
    if step == "rename-bone":  # rename-bone IN.blend OUT.blend OLD NEW
        do_open(args[0])
        arma = [o for o in bpy.data.objects if o.type == "ARMATURE"][0]
        arma.data.bones[args[2]].name = args[3]
        bpy.ops.wm.save_as_mainfile(filepath=args[1])
        return 0
    print(f"FAIL: unknown step {step}", file=sys.stderr)
    return 1


try:
    code = main(sys.argv[sys.argv.index("--") + 1:])
except Exception:
    traceback.print_exc()
    code = 1
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)
