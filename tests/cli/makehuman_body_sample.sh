#!/usr/bin/env bash
# samples/makehuman_body (the MakeHuman body with eight torque channels: shoulders, elbows, knees,
# ankles; see its README): generate it from ../shared/data/MakeHuman_MPFB2 twice and compare byte for
# byte, check the multi-channel manifests, the design and the example files (check_body_sample.py),
# inspect the rig and a few examples, run the Khronos validator on the rig and one example when it is
# installed (cli_schema_and_validator installs it), and time the generation. The sample is not shipped
# (about 27 MB): without the data folder the test skips (exit 77).
# Usage: makehuman_body_sample.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
data="$src/../shared/data/MakeHuman_MPFB2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
generated() { (cd "$1" && find . -type f | LC_ALL=C sort); }
same_tree() {
  [ "$(generated "$1")" = "$(generated "$2")" ] || { diff <(generated "$1") <(generated "$2") >&2; return 1; }
  while IFS= read -r f; do cmp -s "$1/$f" "$2/$f" || { echo "differs: $f" >&2; return 1; }; done < <(generated "$1")
}

if [ ! -d "$data" ]; then
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$data not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "SKIP: $data not found"
  exit 77
fi

start=$(date +%s.%N)
"$tsk" synth makehuman --body --data "$data" -o "$work/a" 2>"$work/synth.txt" || fail "synth makehuman --body: $(cat "$work/synth.txt")"
end=$(date +%s.%N)
cat "$work/synth.txt"
echo "generation: $(python3 -c "print(f'{$end - $start:.2f}')") s wall; sample: $(du -sb "$work/a" | cut -f1) bytes in $(generated "$work/a" | wc -l) files"

# A second run is byte-identical; a non-empty -o is refused without --force, and --force rewrites it unchanged.
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" || fail "synth makehuman --body (second run)"
same_tree "$work/a" "$work/b" || fail "two runs of synth makehuman --body differ"
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" 2>"$work/refused.txt"
rc=$?
[ "$rc" = 2 ] && grep -q "not empty" "$work/refused.txt" || fail "synth into a non-empty folder without --force: exit $rc, $(cat "$work/refused.txt")"
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" --force || fail "synth makehuman --body --force"
same_tree "$work/a" "$work/b" || fail "synth --force over the same sample changed it"
echo "deterministic: two runs and a --force rewrite are byte-identical"
# The files read under --data are inputs: -o the data folder itself is refused before anything is written.
cp -r "$data" "$work/mh_data"
"$tsk" -q synth makehuman --body --data "$work/mh_data" -o "$work/mh_data" --force 2>"$work/input.txt"
rc=$?
[ "$rc" = 2 ] && grep -q "is an input" "$work/input.txt" || fail "synth --body -o DATA: exit $rc, $(cat "$work/input.txt")"
[ ! -e "$work/mh_data/rig.glb" ] && [ ! -e "$work/mh_data/manifest.json" ] || fail "synth --body -o DATA wrote into the data folder"
diff -r "$data" "$work/mh_data" >/dev/null || fail "synth --body -o DATA changed the data folder"
# --body belongs to makehuman.
"$tsk" -q synth arm --body -o "$work/c" 2>/dev/null && fail "synth arm --body was accepted"

sample="$work/a"
python3 "$src/tests/cli/check_body_sample.py" "$sample" "$data" "$work/synth.txt" || fail "check_body_sample.py"

# The rig as the loader sees it (the one-arm sample's rig: 53 joints, 13,380 vertices, 8 influence slots).
"$tsk" inspect "$sample/rig.glb" --format json >"$work/inspect.json" 2>&1 || fail "inspect rig.glb: $(cat "$work/inspect.json")"
python3 - "$work/inspect.json" <<'PY' || fail "rig.glb is not the documented rig"
import json, sys
m = json.load(open(sys.argv[1]))["meshes"][0]
got = (m["mesh_name"], m["vertices"], m["welded_vertices"], m["triangles"], m["joint_sets"], m["max_influences"], len(m["joints"]), m["renormalized_vertices"])
assert got == ("body", 13380, 13380, 26756, 2, 6, 53, 0), got
PY
for f in examples/000.glb examples/059.glb heldout/019.glb; do
  "$tsk" inspect "$sample/$f" >"$work/inspect_example.txt" 2>&1 || fail "inspect $f: $(cat "$work/inspect_example.txt")"
done
echo "inspect: rig.glb and 3 examples load"

npm="$work/../npm"
if [ -d "$npm/node_modules/gltf-validator" ] && command -v node >/dev/null; then
  node "$src/tests/cli/run_gltf_validator.mjs" --modules "$npm" "$sample/rig.glb" "$sample/examples/000.glb" >"$work/validator.txt" 2>&1 ||
    fail "glTF-Validator: $(grep -E 'ERROR|WARNING' "$work/validator.txt" | head -5)"
  echo "glTF-Validator: no error or warning on rig.glb and examples/000.glb ($(grep -c INFO "$work/validator.txt") infos)"
else
  echo "NOTE: no gltf-validator in $npm (cli_schema_and_validator installs it): validation skipped"
fi

# ---- The several-channel fit (docs/method.md §13): fit, lint, and eval on heldout.json: the torque
# model's held-out MSE / LBS (issue target 0.005), beside pose-space correctives, and each channel's
# separability, printed for the log.
t0=$(date +%s.%N)
"$tsk" -q fit "$sample/manifest.json" -o "$work/fit.glb" 2>"$work/fit.txt" || fail "fit: $(cat "$work/fit.txt")"
t1=$(date +%s.%N)
"$tsk" lint "$work/fit.glb" >"$work/lint.txt" 2>&1 || fail "lint: $(tail -5 "$work/lint.txt")"
t2=$(date +%s.%N)
python3 -c "import sys; a, b, c = map(float, sys.argv[1:]); print(f'fit {b - a:.1f} s, lint {c - b:.1f} s (wall, at this machine\'s load)')" "$t0" "$t1" "$t2"
"$tsk" -q eval "$sample/manifest.json" --heldout "$sample/heldout.json" --format json >"$work/eval.json" 2>"$work/eval.txt" ||
  fail "eval --heldout: $(cat "$work/eval.txt")"
python3 - "$work/eval.json" <<'PY' || fail "held-out error"
import json, sys
j = json.load(open(sys.argv[1]))
r = j["mse_over_lbs"]
print(f"  held-out MSE / LBS: torque model {r['torque_model']:.4g}, pose-space correctives {r['pose_space_correctives']:.4g}")
for s in j["separation"]:
    print(f"  {s['channel']:<12} {s['triangles']:5d} triangles, alone at max: outside its triangles {100 * s['outside_over_peak']:.2f}% of its peak")
assert len(j["separation"]) == 8, "eight channels"
assert r["torque_model"] <= 0.005, f"torque model held-out MSE / LBS {r['torque_model']} above 0.005"
assert all(s["peak"] > 0 for s in j["separation"]), "a channel that moves nothing"
PY
echo "PASS"
