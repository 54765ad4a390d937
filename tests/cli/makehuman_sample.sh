#!/usr/bin/env bash
# samples/makehuman_arm (the MakeHuman body with its game-engine rig, right-elbow examples; see its
# README): regenerate it from ../shared/data/MakeHuman_MPFB2 twice and compare byte for byte with
# each other and with the shipped copy, then fit, eval --heldout and lint the fitted asset.
# Without the data folder the shipped copy is fitted and evaluated alone (the determinism checks are
# skipped with a note).
# Usage: makehuman_sample.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
data="$src/../shared/data/MakeHuman_MPFB2"
shipped="$src/samples/makehuman_arm"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The files synth writes (README.md is hand-written).
generated() { (cd "$1" && find . -type f ! -name README.md | LC_ALL=C sort); }
same_tree() {
  [ "$(generated "$1")" = "$(generated "$2")" ] || { diff <(generated "$1") <(generated "$2") >&2; return 1; }
  while IFS= read -r f; do cmp -s "$1/$f" "$2/$f" || { echo "differs: $f" >&2; return 1; }; done < <(generated "$1")
}

sample="$shipped"
if [ -d "$data" ]; then
  "$tsk" synth makehuman --data "$data" -o "$work/a" 2>"$work/synth.txt" || fail "synth makehuman: $(cat "$work/synth.txt")"
  cat "$work/synth.txt"
  "$tsk" -q synth makehuman --data "$data" -o "$work/b" || fail "synth makehuman (second run)"
  same_tree "$work/a" "$work/b" || fail "two runs of synth makehuman differ"
  if [ -d "$shipped" ]; then
    same_tree "$shipped" "$work/a" || fail "samples/makehuman_arm differs from a fresh synth (regenerate: torqueskin synth makehuman --data $data -o samples/makehuman_arm --force)"
    echo "deterministic: two runs and the shipped copy are byte-identical"
  fi
  sample="$work/a"
else
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$data not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "NOTE: $data not found: checking the shipped copy only"
fi
[ -f "$sample/manifest.json" ] || fail "no sample at $sample"

# The rig as the loader sees it: 53 joints, 13,380 vertices, 8 influence slots.
"$tsk" inspect "$sample/rig.glb" --format json >"$work/inspect.json" 2>&1 || fail "inspect rig.glb: $(cat "$work/inspect.json")"
python3 - "$work/inspect.json" <<'PY' || fail "rig.glb is not the documented rig"
import json, sys
m = json.load(open(sys.argv[1]))["meshes"][0]
got = (m["mesh_name"], m["vertices"], m["welded_vertices"], m["triangles"], m["joint_sets"], m["max_influences"], len(m["joints"]), m["renormalized_vertices"])
assert got == ("body", 13380, 13380, 26756, 2, 6, 53, 0), got
PY

"$tsk" -q fit "$sample/manifest.json" -o "$work/fit.glb" 2>"$work/fit.txt" || fail "fit: $(cat "$work/fit.txt")"
"$tsk" eval "$sample/manifest.json" --heldout "$sample/heldout.json" --format json >"$work/eval.json" 2>"$work/eval.txt" ||
  fail "eval --heldout: $(cat "$work/eval.txt")"
python3 - "$work/eval.json" <<'PY' || fail "held-out error bound"
import json, sys
j = json.load(open(sys.argv[1]))
rows = {m["method"]: m for m in j["methods"]}
for name, m in rows.items():
    print(f"  {name:<28} held-out MSE / LBS = {m['ratio_to_lbs']:.4g}")
r = rows["f_r deg 2, f_s deg 2"]["ratio_to_lbs"]
# Measured 0.0055 (README): the 20x bound of the real-asset tests, with room to spare.
assert r <= 0.05, f"torque model MSE / LBS = {r} > 0.05"
PY
# The parent-joint held-out sets exist and are measured (upperarm_r turned 30 / 60 deg beyond rest).
for h in heldout_parent heldout_parent_30 heldout_parent_60; do
  [ -f "$sample/$h.json" ] || fail "no $h.json in $sample"
done
"$tsk" -q eval "$sample/manifest.json" --heldout "$sample/heldout_parent_30.json" --format json >"$work/eval_parent.json" ||
  fail "eval --heldout heldout_parent_30.json"
python3 - "$work/eval_parent.json" <<'PY' || fail "heldout_parent_30 measured"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["examples_measured"] == 4, j["examples_measured"]
r = {m["method"]: m["ratio_to_lbs"] for m in j["methods"]}
print("  heldout_parent_30: torque model / LBS = %.4g, pose-space corrective / LBS = %.4g" % (r["f_r deg 2, f_s deg 2"], r["pose-space corrective"]))
PY
"$tsk" lint "$work/fit.glb" >"$work/lint.txt" 2>&1 || fail "lint: $(tail -5 "$work/lint.txt")"
echo "PASS"
