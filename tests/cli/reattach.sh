#!/usr/bin/env bash
# `torqueskin reattach` on samples/arm's fitted asset after real optimisers rewrote it (issue 16):
# gltfpack (default quantization and -noq) and glTF-Transform (weld, reorder, draco, optimize without
# simplification, with and without quantization) drop TSK_torque_skinning; reattach must carry it over so
# that (a) `torqueskin lint` finds nothing (--fail-on warning), (b) the Khronos glTF-Validator reports
# 0 errors and 0 warnings, (c) the re-attached asset posed at an example pose and mid torque is within
# 1e-4 of the bounding-box diagonal of the fitted asset posed alike (vertices paired by position, the
# two posed at rest). glTF-Transform's `optimize` with its default simplification must be refused with
# counts. Also: the spec's conformance rules (check_tsk_conformance.py), renamed joints and coarse
# quantization refused, the output never over an input, bytes deterministic; a two-channel (layout
# version 2) model through gltfpack -noq and reorder.
# Tools: npm gltfpack and @gltf-transform/cli in SCRATCH_DIR/../npm (installed there when missing, as
# tools/dev/test.sh does), the validator as schema_and_validator.sh; numpy from the tests' venv.
# Usage: reattach.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
here=$(cd "$src/tests/cli" && pwd)
tests_dir=$(cd "$scratch/.." && pwd)
src=$(cd "$src" && pwd)
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
cd "$scratch" || exit 1
npm_dir="$tests_dir/npm"
if [ ! -x "$npm_dir/node_modules/.bin/gltfpack" ] || [ ! -x "$npm_dir/node_modules/.bin/gltf-transform" ] ||
  [ ! -d "$npm_dir/node_modules/gltf-validator" ]; then
  mkdir -p "$npm_dir"
  npm install --prefix "$npm_dir" --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 gltfpack@1.3.0 @gltf-transform/cli@4.5.1 ||
    { echo "FAIL: npm install of gltfpack / @gltf-transform/cli failed (is the registry reachable?)" >&2; exit 1; }
fi
gltfpack="$npm_dir/node_modules/.bin/gltfpack"
gt="$npm_dir/node_modules/.bin/gltf-transform"
python=python3
[ -x "$tests_dir/pyvenv/bin/python" ] && python="$tests_dir/pyvenv/bin/python"
"$python" -c 'import numpy' 2> /dev/null || { echo "FAIL: numpy is missing (tools/dev/test.sh makes build/tests/pyvenv)" >&2; exit 1; }

"$bin" -q fit "$src/samples/arm/manifest.json" -o fitted.glb || { echo "FAIL: fit samples/arm" >&2; exit 1; }
pose="$src/samples/arm/examples/007.glb"
"$bin" -q pose fitted.glb --pose fitted.glb --torque 0 -o ref_rest.glb || { echo "FAIL: pose at rest" >&2; exit 1; }
"$bin" -q pose fitted.glb --pose "$pose" --torque 20 -o ref_posed.glb || { echo "FAIL: pose" >&2; exit 1; }

# check CASE: reattach CASE.glb, lint it, validate it, pose it and compare.
check() {
  local name=$1 out
  checked=$((checked + 1))
  if ! out=$("$bin" reattach "$name.glb" --model fitted.glb -o "re_$name.glb" 2>&1); then
    fail "$name: reattach: $out"
    return
  fi
  echo "$out" > "log_$name.txt"
  echo "$name: $(grep -E 'POSITION|matched|kept' <<< "$out" | tr '\n' ' ')"
  "$bin" lint --fail-on warning "re_$name.glb" > "lint_$name.txt" 2>&1 || { fail "$name: lint: $(head -5 "lint_$name.txt")"; }
  # 0 errors, 0 warnings; except those the tool's own output already has (gltfpack's skinned mesh node
  # with a transform, under a parent), which reattach keeps as it keeps the rest of the asset.
  node "$here/run_gltf_validator.mjs" --modules "$npm_dir" "re_$name.glb" > "validator_$name.txt" 2>&1
  node "$here/run_gltf_validator.mjs" --modules "$npm_dir" "$name.glb" > "validator_in_$name.txt" 2>&1
  local got had
  got=$(grep -E '^(re_)?'"$name"'.glb: (ERROR|WARNING)' "validator_$name.txt" | sed 's/^re_//' | sort)
  had=$(grep -E '^'"$name"'.glb: (ERROR|WARNING)' "validator_in_$name.txt" | sort)
  grep -qE ': 0 errors, [0-9]+ warnings' "validator_$name.txt" || fail "$name: glTF-Validator: $(tail -3 "validator_$name.txt")"
  [ "$got" = "$had" ] || fail "$name: glTF-Validator reports what the input did not: $(diff <(echo "$had") <(echo "$got") | head -5)"
  [ -z "$got" ] || echo "  glTF-Validator: only the input's own: $(tr '\n' ' ' <<< "$got" | cut -c1-200)"
  "$bin" -q pose "re_$name.glb" --pose fitted.glb --torque 0 -o "rest_$name.glb" || { fail "$name: pose at rest"; return; }
  "$bin" -q pose "re_$name.glb" --pose "$pose" --torque 20 -o "posed_$name.glb" || { fail "$name: pose"; return; }
  "$python" "$here/compare_posed_by_position.py" ref_rest.glb "rest_$name.glb" ref_posed.glb "posed_$name.glb" 1e-4 > "compare_$name.txt" ||
    fail "$name: posed result differs: $(cat "compare_$name.txt")"
  echo "  $(cat "compare_$name.txt")"
}

# The rewrites (each tool's defaults unless named).
"$gltfpack" -i fitted.glb -o gltfpack.glb > /dev/null 2>&1 || fail "gltfpack"
"$gltfpack" -i fitted.glb -o gltfpack_noq.glb -noq > /dev/null 2>&1 || fail "gltfpack -noq"
"$gt" weld fitted.glb weld.glb > /dev/null 2>&1 || fail "gltf-transform weld"
"$gt" reorder fitted.glb reorder.glb > /dev/null 2>&1 || fail "gltf-transform reorder"
"$gt" draco fitted.glb draco.glb > /dev/null 2>&1 || fail "gltf-transform draco"
"$gt" optimize fitted.glb optimize_nosimplify.glb --simplify false --compress false > /dev/null 2>&1 || fail "gltf-transform optimize"
"$gt" optimize fitted.glb optimize_quantize.glb --simplify false --compress quantize > /dev/null 2>&1 || fail "gltf-transform optimize"
"$gt" optimize fitted.glb optimize_simplify.glb --compress false > /dev/null 2>&1 || fail "gltf-transform optimize"
# EXT_meshopt_compression (gltfpack -c; glTF-Transform optimize's default compression): read, and
# written compressed again (same modes, filter NONE).
"$gltfpack" -i fitted.glb -o gltfpack_meshopt.glb -c > /dev/null 2>&1 || fail "gltfpack -c"
"$gt" optimize fitted.glb optimize_meshopt.glb --simplify false > /dev/null 2>&1 || fail "gltf-transform optimize --simplify false"
# The identity: the fitted asset itself.
cp fitted.glb identity.glb
cases=(identity gltfpack gltfpack_noq gltfpack_meshopt weld reorder draco optimize_nosimplify optimize_quantize optimize_meshopt)
# Blender's import with "merge vertices" and export, when Blender is installed (its glTF importer
# needs numpy's removed alias np.bool: /work/shared/notes/BUILDING.md).
if command -v blender > /dev/null; then
  cat > blender_round_trip.py <<'PY'
import sys
import numpy
if not hasattr(numpy, "bool"):
    numpy.bool = bool
import bpy
src, dst = sys.argv[sys.argv.index("--") + 1 :]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src, merge_vertices=True)
bpy.ops.export_scene.gltf(filepath=dst, export_format="GLB")
PY
  if blender -b --factory-startup --python-exit-code 1 --python blender_round_trip.py -- fitted.glb blender.glb > blender.log 2>&1 &&
    [ -s blender.glb ]; then
    cases+=(blender)
  else
    fail "blender round trip: $(tail -3 blender.log)"
  fi
else
  echo "skip Blender: not installed"
fi
for name in "${cases[@]}"; do check "$name"; done

# The spec's Validation rules (V1-V14), checked independently of the C++ reader.
checked=$((checked + 1))
outputs=()
# (The checker reads no EXT_meshopt_compression: the meshopt outputs' uncompressed counterparts,
# re_gltfpack and re_optimize_quantize, carry the same extension data.)
for name in "${cases[@]}"; do [[ $name != *meshopt ]] && [ -f "re_$name.glb" ] && outputs+=("re_$name.glb"); done
"$python" "$here/check_tsk_conformance.py" "${outputs[@]}" > conformance.txt 2>&1 ||
  fail "conformance: $(grep -v '^ok' conformance.txt | head -5)"

# Meshopt inputs: the output is compressed again (check above: lint --fail-on warning, validator, posed
# results, our own reader through `torqueskin pose`), says so in a note, declares the extension where the
# input did, and is smaller than the re-attached output of the same tool without meshopt.
for name in gltfpack_meshopt optimize_meshopt; do
  checked=$((checked + 1))
  [ -f "re_$name.glb" ] || { fail "$name: no output"; continue; }
  grep -qE "kept EXT_meshopt_compression on [0-9]+ buffer views" "log_$name.txt" || fail "$name: no note about meshopt: $(cat "log_$name.txt")"
  grep -qiE "warning.*meshopt" "log_$name.txt" && fail "$name: still warns about meshopt"
  "$python" - "$name.glb" "re_$name.glb" > "meshopt_$name.txt" 2>&1 <<'PY' || fail "$name: $(cat "meshopt_$name.txt")"
import json, struct, sys
def doc(path):
    data = open(path, "rb").read()
    n = struct.unpack_from("<I", data, 12)[0]
    return json.loads(data[20 : 20 + n])
src, out = doc(sys.argv[1]), doc(sys.argv[2])
ext = "EXT_meshopt_compression"
for key in ("extensionsUsed", "extensionsRequired"):
    if (ext in src.get(key, [])) != (ext in out.get(key, [])):
        sys.exit(f"{key}: the input {'has' if ext in src.get(key, []) else 'lacks'} {ext}, the output does not follow")
views = [v for v in out["bufferViews"] if ext in v.get("extensions", {})]
if not views:
    sys.exit("no compressed bufferView in the output")
fallback = [i for i, b in enumerate(out["buffers"]) if b.get("extensions", {}).get(ext, {}).get("fallback") and "uri" not in b]
if fallback != [1]:
    sys.exit(f"expected one uri-less fallback buffer 1, got {fallback}")
print(f"{len(views)} compressed views")
PY
done
before=$(stat -c %s re_gltfpack.glb) after=$(stat -c %s re_gltfpack_meshopt.glb)
echo "gltfpack: re-attached uncompressed $before bytes, gltfpack -c re-attached $after bytes"
[ "$after" -lt "$before" ] || fail "re_gltfpack_meshopt.glb ($after bytes) is not smaller than re_gltfpack.glb ($before bytes)"
before=$(stat -c %s re_optimize_quantize.glb) after=$(stat -c %s re_optimize_meshopt.glb)
echo "optimize: re-attached quantized $before bytes, meshopt re-attached $after bytes"
[ "$after" -lt "$before" ] || fail "re_optimize_meshopt.glb ($after bytes) is not smaller than re_optimize_quantize.glb ($before bytes)"

# Each rewrite lost the extension (else the test proves nothing).
for name in gltfpack weld draco optimize_quantize; do
  grep -qa TSK_torque_skinning "$name.glb" && fail "$name.glb still carries the extension"
done
# Draco kept, quantization kept.
grep -qa KHR_draco_mesh_compression re_draco.glb || fail "re_draco.glb lost KHR_draco_mesh_compression"
grep -qa KHR_mesh_quantization re_gltfpack.glb || fail "re_gltfpack.glb lost KHR_mesh_quantization"

# Simplified: refused with counts and the way out.
checked=$((checked + 1))
out=$("$bin" -q reattach optimize_simplify.glb --model fitted.glb -o re_simplify.glb 2>&1)
rc=$?
echo "optimize (simplified): exit $rc: $out"
[ "$rc" = 1 ] || fail "simplified mesh: exit $rc, expected 1"
grep -qE "^error: optimize_simplify.glb: /meshes/0: [0-9]+ of 962 model vertices have no match within [0-9.e+-]+; the mesh was simplified" <<< "$out" ||
  fail "simplified mesh: message: $out"
grep -qF "re-run torqueskin fit on the optimized rig" <<< "$out" || fail "simplified mesh: no advice: $out"
[ ! -e re_simplify.glb ] || fail "a refused reattach wrote its output"

# Positions quantized so coarsely that vertices merged (gltfpack -vp 6): refused, naming the step; a
# --tolerance below the quantization: refused with counts.
checked=$((checked + 1))
"$gltfpack" -i fitted.glb -o coarse.glb -vp 6 > /dev/null 2>&1 || fail "gltfpack -vp 6"
out=$("$bin" -q reattach coarse.glb --model fitted.glb -o re_coarse.glb 2>&1)
rc=$?
[ "$rc" = 1 ] && grep -qE "[0-9]+ of 962 model vertices have no match within .*quantized too coarsely" <<< "$out" ||
  fail "gltfpack -vp 6: exit $rc: $out"
checked=$((checked + 1))
out=$("$bin" -q reattach gltfpack.glb --model fitted.glb --tolerance 1e-7 -o re_tight.glb 2>&1)
rc=$?
[ "$rc" = 1 ] && grep -qF "962 of 962 model vertices have no match within 1e-07" <<< "$out" || fail "--tolerance 1e-7: exit $rc: $out"
[ ! -e re_coarse.glb ] && [ ! -e re_tight.glb ] || fail "a refused reattach wrote its output"

# A renamed joint: refused naming it.
"$python" - gltfpack.glb renamed.glb <<'PY'
import json, struct, sys
data = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", data, 12)[0]
doc = json.loads(data[20 : 20 + n])
for node in doc["nodes"]:
    if node.get("name") == "elbow":
        node["name"] = "elbow.001"
text = json.dumps(doc).encode()
text += b" " * (-len(text) % 4)
rest = data[20 + n :]
out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + len(rest)) + struct.pack("<II", len(text), 0x4E4F534A) + text + rest
open(sys.argv[2], "wb").write(out)
PY
checked=$((checked + 1))
out=$("$bin" -q reattach renamed.glb --model fitted.glb -o re_renamed.glb 2>&1)
rc=$?
[ "$rc" = 1 ] && grep -qF "'elbow'" <<< "$out" && grep -qF "/skins/0/joints" <<< "$out" || fail "renamed joint: exit $rc: $out"

# Several torque channels (layout version 2): each channel's triangle list and delta predictors follow
# the rewritten triangle order. A two-channel arm (make_two_channel_set.py: elbow and a shoulder bump)
# through gltfpack -noq (reorders) and glTF-Transform reorder; posed with both channels loaded.
"$python" "$here/make_two_channel_set.py" "$src/samples/arm" two_set > /dev/null || fail "making the two-channel set"
"$bin" -q fit two_set/manifest.json -o two.glb || fail "fit of the two-channel set"
"$bin" -q pose two.glb --pose two.glb --torque elbow=0,shoulder=0 -o two_ref_rest.glb || fail "two: pose at rest"
"$bin" -q pose two.glb --pose "$pose" --torque elbow=20,shoulder=20 -o two_ref_posed.glb || fail "two: pose"
"$gltfpack" -i two.glb -o two_gltfpack_noq.glb -noq > /dev/null 2>&1 || fail "gltfpack -noq of the two-channel arm"
"$gt" reorder two.glb two_reorder.glb > /dev/null 2>&1 || fail "gltf-transform reorder of the two-channel arm"
for name in two_gltfpack_noq two_reorder; do
  checked=$((checked + 1))
  grep -qa TSK_torque_skinning "$name.glb" && { fail "$name.glb still carries the extension"; continue; }
  out=$("$bin" -q reattach "$name.glb" --model two.glb -o "re_$name.glb" 2>&1) || { fail "$name: reattach: $out"; continue; }
  "$bin" lint --fail-on warning "re_$name.glb" > "lint_$name.txt" 2>&1 || fail "$name: lint: $(head -5 "lint_$name.txt")"
  grep -qa '"torques"' "re_$name.glb" || fail "re_$name.glb has no torque channels"
  "$bin" -q pose "re_$name.glb" --pose two.glb --torque elbow=0,shoulder=0 -o "rest_$name.glb" || { fail "$name: pose at rest"; continue; }
  "$bin" -q pose "re_$name.glb" --pose "$pose" --torque elbow=20,shoulder=20 -o "posed_$name.glb" || { fail "$name: pose"; continue; }
  "$python" "$here/compare_posed_by_position.py" two_ref_rest.glb "rest_$name.glb" two_ref_posed.glb "posed_$name.glb" 1e-4 > "compare_$name.txt" ||
    fail "$name: posed result differs: $(cat "compare_$name.txt")"
  echo "$name: $(cat "compare_$name.txt")"
done

# Deterministic bytes; never over an input.
checked=$((checked + 1))
"$bin" -q reattach gltfpack.glb --model fitted.glb -o again.glb && cmp -s again.glb re_gltfpack.glb || fail "reattach is not deterministic"
checked=$((checked + 1))
cp gltfpack.glb gltfpack_before.glb
out=$("$bin" -q reattach gltfpack.glb --model fitted.glb -o gltfpack.glb 2>&1)
rc=$?
[ "$rc" = 2 ] && cmp -s gltfpack.glb gltfpack_before.glb || fail "-o over the input: exit $rc: $out"

[ "$status" = 0 ] && echo "reattach: ok, $checked checks"
exit "$status"
