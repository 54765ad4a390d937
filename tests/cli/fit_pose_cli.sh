#!/usr/bin/env bash
# The CLI's main job and its error handling: fit → pose on a generated arm; bad input gets a clear
# error and a non-zero exit; outputs never overwrite inputs; the same inputs give the same bytes.
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_error() {  # expect_error CODE PATTERN -- command...
  local code="$1" pattern="$2"; shift 3
  "$@" >"$work/out.txt" 2>"$work/err.txt"; local rc=$?
  [ "$rc" = "$code" ] || fail "expected exit $code, got $rc from: $* ($(cat "$work/err.txt"))"
  grep -q -- "$pattern" "$work/err.txt" || fail "expected '$pattern' in the error of: $* (got: $(cat "$work/err.txt"))"
}

"$tsk" -q synth arm -o "$work/arm" || fail "synth"
m="$work/arm/manifest.json"
"$tsk" -q fit "$m" -o "$work/a.glb" || fail "fit"
"$tsk" fit "$m" -o "$work/b.glb" -q || fail "fit with -q after the subcommand"
cmp -s "$work/a.glb" "$work/b.glb" || fail "two fits of the same input differ"
"$tsk" -q fit "$m" -o "$work/a.gltf" || fail "fit to .gltf"
[ -f "$work/a.bin" ] || fail ".gltf output has no .bin beside it"

for t in 0 20 40; do
  "$tsk" -q pose "$work/a.glb" --pose "$work/arm/heldout/003.glb" --torque "$t" -o "$work/posed_$t.glb" || fail "pose at $t"
done
cmp -s "$work/posed_0.glb" "$work/posed_40.glb" && fail "torque 0 and 40 give the same posed mesh"
# A pose file that holds only the node hierarchy (no mesh) works too.
python3 - "$work/arm/heldout/003.glb" "$work/nodes_only.gltf" <<'PY' || fail "making a nodes-only pose file"
import json, struct, sys
data = open(sys.argv[1], 'rb').read()
n = struct.unpack('<I', data[12:16])[0]
doc = json.loads(data[20:20 + n])
nodes = [{k: v for k, v in node.items() if k in ('name', 'translation', 'rotation', 'scale', 'children')} for node in doc['nodes']]
json.dump({"asset": {"version": "2.0"}, "nodes": nodes, "scenes": [{"nodes": [0]}], "scene": 0}, open(sys.argv[2], 'w'))
PY
"$tsk" -q pose "$work/a.glb" --pose "$work/nodes_only.gltf" --torque 40 -o "$work/posed_nodes_only.glb" || fail "pose from a nodes-only file"
cmp -s "$work/posed_40.glb" "$work/posed_nodes_only.glb" || fail "a nodes-only pose file gives a different result"
# --node picks the node carrying the extension: by name or by index, the same result; an unknown one
# is an error listing the nodes that carry it.
mesh_node=$(python3 -c 'import json, sys; m = json.load(open(sys.argv[1])); print(m.get("mesh", ""))' "$work/arm/manifest.json")
[ -n "$mesh_node" ] || fail "the arm manifest names no mesh node"
"$tsk" -q pose "$work/a.glb" --pose "$work/nodes_only.gltf" --torque 40 -o "$work/posed_by_node.glb" --node "$mesh_node" || fail "pose --node $mesh_node"
cmp -s "$work/posed_40.glb" "$work/posed_by_node.glb" || fail "pose --node $mesh_node gives a different result"
expect_error 1 "nodes carrying TSK_torque_skinning: '$mesh_node'" -- "$tsk" pose "$work/a.glb" --pose "$work/nodes_only.gltf" --torque 40 -o "$work/x.glb" --node no_such_node

# Bad input: clear errors, non-zero exits.
expect_error 2 "does not exist\|not found" -- "$tsk" fit "$work/nope.json" -o "$work/x.glb"
expect_error 2 "is an input" -- "$tsk" fit "$m" -o "$work/arm/rig.glb"
cp "$m" "$work/arm/bad_joint.json"; sed -i 's/"elbow"/"knee"/' "$work/arm/bad_joint.json"
expect_error 1 "/torque/joint" -- "$tsk" fit "$work/arm/bad_joint.json" -o "$work/x.glb"
cp "$m" "$work/arm/bad_file.json"; sed -i 's#examples/004.glb#examples/404.glb#' "$work/arm/bad_file.json"
expect_error 2 "404.glb: file not found" -- "$tsk" fit "$work/arm/bad_file.json" -o "$work/x.glb"
expect_error 1 "no node carries TSK_torque_skinning" -- "$tsk" pose "$work/arm/rig.glb" --pose "$work/arm/heldout/003.glb" --torque 1 -o "$work/x.glb"
expect_error 2 "finite" -- "$tsk" pose "$work/a.glb" --pose "$work/arm/heldout/003.glb" --torque nan -o "$work/x.glb"
expect_error 2 "must end in .glb or .gltf" -- "$tsk" fit "$m" -o "$work/x.obj"
# NaN in an example's positions is named with its vertex.
python3 - "$work/arm/examples/007.glb" "$work/arm/examples/nan.glb" <<'PY' || fail "making a NaN example"
import json, struct, sys
data = bytearray(open(sys.argv[1], 'rb').read())
n = struct.unpack('<I', data[12:16])[0]
doc = json.loads(data[20:20 + n])
acc = doc['accessors'][doc['meshes'][0]['primitives'][0]['attributes']['POSITION']]
view = doc['bufferViews'][acc['bufferView']]
at = 20 + n + 8 + view.get('byteOffset', 0) + acc.get('byteOffset', 0) + 12 * 5
data[at:at + 4] = struct.pack('<f', float('nan'))
open(sys.argv[2], 'wb').write(data)
PY
cp "$m" "$work/arm/nan.json"; sed -i 's#examples/007.glb#examples/nan.glb#' "$work/arm/nan.json"
expect_error 1 "vertex 5 is not finite" -- "$tsk" fit "$work/arm/nan.json" -o "$work/x.glb"
[ ! -e "$work/x.glb" ] || fail "a failed fit left an output file"
# bench: both timings, their ratio, the model's sizes (the figure is measured elsewhere, not asserted).
"$tsk" bench "$work/a.glb" --frames 3 --format json > "$work/bench.json" || fail "bench"
python3 - "$work/bench.json" <<'PY' || fail "bench output"
import json, math, sys
j = json.load(open(sys.argv[1]))
for k in ("tsk_ms_per_frame", "lbs_ms_per_frame", "ratio", "lbs_welded_ms_per_frame", "ratio_welded"):
    assert math.isfinite(j[k]) and j[k] > 0, (k, j[k])
assert abs(j["ratio"] - j["tsk_ms_per_frame"] / j["lbs_ms_per_frame"]) < 1e-9 * j["ratio"], j
assert abs(j["ratio_welded"] - j["tsk_ms_per_frame"] / j["lbs_welded_ms_per_frame"]) < 1e-9 * j["ratio_welded"], j
assert 0 < j["welded_vertices"] <= j["vertices"], j
assert abs(j["free_fraction"] - j["free_vertices"] / j["welded_vertices"]) < 1e-12, j
assert 0 < j["free_vertices"] < j["vertices"] and 0 < j["active_triangles"] <= j["triangles"], j
PY
# --free-rings 0 (no dilation around the high-error vertices) frees fewer vertices than the default 1,
# and --repetitions reaches the report.
"$tsk" -q fit "$m" -o "$work/rings0.glb" --free-rings 0 || fail "fit --free-rings 0"
"$tsk" bench "$work/rings0.glb" --frames 2 --repetitions 3 --stages --format json > "$work/bench0.json" || fail "bench rings0"
python3 - "$work/bench.json" "$work/bench0.json" <<'PY' || fail "--free-rings 0 should free fewer vertices"
import json, sys
one, zero = (json.load(open(p)) for p in sys.argv[1:])
assert 0 < zero["free_vertices"] < one["free_vertices"], (zero["free_vertices"], one["free_vertices"])
assert zero["repetitions"] == 3, zero
# --stages: every step of the evaluation, timed; the per-triangle step and the solve do run.
names = ["skeleton", "skinning", "features", "right_hand_side", "triangles", "solve", "scatter", "normals"]
assert list(zero["stages"]) == names, zero.get("stages")
for k, v in zero["stages"].items():
    assert v["ms_per_frame"] >= 0 and abs(v["lbs_frames"] - v["ms_per_frame"] / zero["lbs_ms_per_frame"]) < 1e-9 + 1e-9 * v["lbs_frames"], (k, v)
assert zero["stages"]["triangles"]["ms_per_frame"] > 0 and zero["stages"]["solve"]["ms_per_frame"] > 0, zero["stages"]
assert "stages" not in one, one
PY
expect_error 2 "does not exist" -- "$tsk" bench "$work/missing.glb"
echo "fit_pose_cli: all checks passed"
