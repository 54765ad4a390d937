#!/usr/bin/env python3
"""Validates TSK_torque_skinning extension objects and fit manifests against the JSON Schemas in
schemas/ with jsonschema's Draft 2020-12 validator.

  check_tsk_schema.py --schemas DIR [--asset FILE.glb|.gltf]... [--manifest FILE.json]...

Every node extension in each asset (nodes[*].extensions.TSK_torque_skinning, read from the GLB JSON
chunk or the .gltf) is validated against node.TSK_torque_skinning.schema.json; each asset must carry at
least one. Each manifest is validated against examples.schema.json. The schemas themselves are checked
against the 2020-12 metaschema, and a few deliberately broken copies of the first extension object and
the first manifest must be rejected (so a schema that accepts everything cannot pass).
Exit 0 when everything validates, 1 otherwise.
"""

import argparse
import copy
import json
import os
import sys

from jsonschema import Draft202012Validator

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tsk_gltf  # noqa: E402


def pointer(path):
    return "/" + "/".join(str(p) for p in path) if path else ""


def load_schema(path):
    with open(path, encoding="utf-8") as f:
        schema = json.load(f)
    Draft202012Validator.check_schema(schema)
    if "$id" not in schema:
        raise SystemExit(f"{path}: the schema has no $id")
    return Draft202012Validator(schema)


def report(validator, instance, where):
    errors = sorted(validator.iter_errors(instance), key=lambda e: list(e.absolute_path))
    for e in errors:
        print(f"FAIL {where}{pointer(list(e.absolute_path))}: {e.message}")
    return len(errors)


def must_reject(validator, instance, label):
    if validator.is_valid(instance):
        print(f"FAIL schema self-test: the schema accepts a broken object ({label})")
        return 1
    return 0


def extension_mutations(ext):
    """(label, broken copy) pairs that the extension schema must reject."""
    out = []

    def mutate(label, fn):
        broken = copy.deepcopy(ext)
        fn(broken)
        out.append((label, broken))

    mutate("no version", lambda e: e.pop("version"))
    mutate("version 2", lambda e: e.__setitem__("version", 2))
    mutate("unknown formulation", lambda e: e.__setitem__("formulation", "absolute"))
    mutate("no poisson", lambda e: e.pop("poisson"))
    mutate("no feature terms", lambda e: e["features"].pop("terms"))
    mutate("unknown feature terms", lambda e: e["features"].__setitem__("terms", "linear"))
    mutate("negative accessor", lambda e: e["surface"].__setitem__("weldMap", -1))
    mutate("accessor as string", lambda e: e["poisson"]["factor"].__setitem__("values", "3"))
    mutate("five blend coefficients", lambda e: e["blend"].__setitem__("rotation", [0.0, 1.0, 0.0, 0.0, 0.0]))
    mutate("no blend coefficient", lambda e: e["blend"].__setitem__("scaleShear", []))
    mutate("3-component quaternion", lambda e: e["features"]["restRotations"].__setitem__(0, [0.0, 0.0, 1.0]))
    mutate("no torque max", lambda e: e["torque"].pop("max"))
    mutate("extensions not an object", lambda e: e.__setitem__("extensions", 5))
    mutate("float64-only blend coefficient", lambda e: e["blend"].__setitem__("rotation", [1e300]))
    mutate("paper without frames", lambda e: (e.__setitem__("formulation", "paper"), e["predictors"].pop("frames", None)))
    return out


def manifest_mutations(m):
    out = []

    def mutate(label, fn):
        broken = copy.deepcopy(m)
        fn(broken)
        out.append((label, broken))

    mutate("no rig", lambda x: x.pop("rig"))
    mutate("no examples", lambda x: x.__setitem__("examples", []))
    mutate("negative joint index", lambda x: x["torque"].__setitem__("joint", -1))
    mutate("joint as number array", lambda x: x["torque"].__setitem__("joint", [1]))
    mutate("example without torque", lambda x: x["examples"][0].pop("torque"))
    mutate("torque as string", lambda x: x["examples"][0].__setitem__("torque", "80"))
    mutate("unit as number", lambda x: x["torque"].__setitem__("unit", 1))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--schemas", required=True, help="folder with node.TSK_torque_skinning.schema.json and examples.schema.json")
    ap.add_argument("--asset", action="append", default=[], help="a .glb or .gltf written by `torqueskin fit`")
    ap.add_argument("--manifest", action="append", default=[], help="a fit manifest")
    args = ap.parse_args()

    ext_validator = load_schema(os.path.join(args.schemas, "node.TSK_torque_skinning.schema.json"))
    manifest_validator = load_schema(os.path.join(args.schemas, "examples.schema.json"))
    failures = 0
    first_ext = first_paper = first_manifest = None

    for path in args.asset:
        try:
            doc, _, _ = tsk_gltf.read_container(path)
        except (OSError, ValueError, tsk_gltf.GltfError) as e:
            print(f"FAIL {path}: cannot read the glTF JSON: {e}")
            failures += 1
            continue
        found = tsk_gltf.tsk_extensions(doc)
        if not found:
            print(f"FAIL {path}: no node carries TSK_torque_skinning")
            failures += 1
        for node, ext in found:
            n = report(ext_validator, ext, f"{path}: /nodes/{node}/extensions/TSK_torque_skinning")
            failures += n
            if n == 0:
                print(f"ok   {path}: /nodes/{node}/extensions/TSK_torque_skinning ({ext.get('formulation')}) matches the schema")
            if first_ext is None:
                first_ext = ext
            if first_paper is None and ext.get("formulation") == "paper":
                first_paper = ext

    for path in args.manifest:
        try:
            with open(path, encoding="utf-8") as f:
                m = json.load(f)
        except (OSError, ValueError) as e:
            print(f"FAIL {path}: cannot read the manifest: {e}")
            failures += 1
            continue
        n = report(manifest_validator, m, f"{path}: ")
        failures += n
        if n == 0:
            print(f"ok   {path}: matches examples.schema.json")
        if first_manifest is None:
            first_manifest = m

    # The schemas must not be vacuous.
    rejected = 0
    for ext in [e for e in (first_ext, first_paper) if e is not None]:
        for label, broken in extension_mutations(ext):
            rejected += 1
            failures += must_reject(ext_validator, broken, label)
    if first_manifest is not None:
        for label, broken in manifest_mutations(first_manifest):
            rejected += 1
            failures += must_reject(manifest_validator, broken, label)
        for label, variant in (("joint by index", 2), ("joint index as digits", "2")):
            ok = copy.deepcopy(first_manifest)
            ok["torque"]["joint"] = variant
            if not manifest_validator.is_valid(ok):
                print(f"FAIL schema self-test: the manifest schema rejects a valid manifest ({label})")
                failures += 1
    if rejected:
        print(f"ok   schema self-test: {rejected} broken objects checked")

    if failures:
        print(f"check_tsk_schema: {failures} problem(s)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
