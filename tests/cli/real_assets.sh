#!/usr/bin/env bash
# Real third-party skinned assets (../shared/data, see its README) through the whole pipeline:
# inspect, synth --from (muscle-model examples on one joint), fit, pose, eval --heldout, lint.
# The torque model must beat LBS on held-out examples by 20x (MSE ratio <= 0.05); the measured
# ratios are printed. ctest label shared-data: skipped (exit 77, ctest's SKIP_RETURN_CODE) when the
# shared data folder is absent, and a failure then when TSK_REQUIRE_SHARED_DATA=1 (as CI sets it).
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
data="$src/../shared/data"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
if [ ! -d "$data" ]; then
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$data not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "SKIP: $data not found"; exit 77
fi

# Every asset file loads, and inspect reports it (text and JSON).
while IFS= read -r f; do
  "$tsk" inspect "$f" >"$work/inspect.txt" 2>&1 || fail "inspect $f: $(cat "$work/inspect.txt")"
  "$tsk" inspect "$f" --format json >"$work/inspect.json" 2>&1 || fail "inspect --format json $f"
  python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["meshes"] and all("error" not in m for m in j["meshes"]), j' \
    "$work/inspect.json" || fail "inspect $f reports a mesh error"
done < <(find "$data" \( -name '*.gltf' -o -name '*.glb' \) | sort)
# Several skinned meshes: an unknown --mesh lists the candidates.
"$tsk" inspect "$data/RobotExpressive/RobotExpressive.glb" --mesh nope >/dev/null 2>"$work/err.txt" && fail "inspect --mesh nope succeeded"
grep -q "candidates: 'HandR_1', 'HandR_2', 'HandL_1', 'HandL_2'" "$work/err.txt" || fail "no candidate list: $(cat "$work/err.txt")"
"$tsk" synth --from "$data/RobotExpressive/RobotExpressive.glb" -o "$work/x" >/dev/null 2>"$work/err.txt" && fail "synth --from with 4 skins and no --mesh succeeded"
grep -q "several skinned mesh nodes" "$work/err.txt" || fail "ambiguous mesh error: $(cat "$work/err.txt")"

# name | rig | extra synth args | lint codes to ignore (the rig's own, carried into the fitted asset)
cases=(
  # SimpleSkin: joint #2 sits on its parent; the parent's bone runs from its skin's middle to the joint.
  "simpleskin|SimpleSkin/SimpleSkin.gltf|--joint 2|"
  "simple|RiggedSimple/glTF/RiggedSimple.gltf||"
  "figure|RiggedFigure/glTF/RiggedFigure.gltf||ACCESSOR_WEIGHTS_NON_NORMALIZED"
  "cesium|CesiumMan/glTF/CesiumMan.gltf||ACCESSOR_WEIGHTS_NON_NORMALIZED"
  "fox|Fox/glTF-Binary/Fox.glb||"
  "robot|RobotExpressive/RobotExpressive.glb|--mesh HandR_2|"
  # Draco 2.1 (2017): the JSON's accessor counts (3,273) are not the decoded ones (3,572). The loader
  # uses the decoded data; lint still counts from the JSON, which fit carries over unchanged.
  "cesium_draco|CesiumMan/glTF-Draco-legacy2017/CesiumMan.gltf|--joint 4|ACCESSOR_WEIGHTS_NON_NORMALIZED,TSK_ACCESSOR_COUNT_MISMATCH"
  "fox_draco|Fox/glTF-Draco-regenerated/Fox.draco.glb|--joint b_RightForeArm_07|"
)
report=""
for c in "${cases[@]}"; do
  IFS='|' read -r name rig extra ignore <<<"$c"
  out="$work/$name"
  # shellcheck disable=SC2086
  "$tsk" synth --from "$data/$rig" $extra -o "$out" 2>"$work/$name.synth.txt" || fail "synth --from $rig: $(cat "$work/$name.synth.txt")"
  n=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["examples"]))' "$out/manifest.json")
  [ "$n" -ge 30 ] || fail "$name: only $n examples"
  # The manifest references the rig itself, relative to the output folder.
  python3 - "$out" "$data/$rig" <<'PY' || fail "$name: manifest does not reference the rig"
import json, os, sys
m = json.load(open(os.path.join(sys.argv[1], "manifest.json")))
assert os.path.samefile(os.path.join(sys.argv[1], m["rig"]), sys.argv[2]), m["rig"]
assert not os.path.isabs(m["rig"]), m["rig"]
PY
  "$tsk" -q fit "$out/manifest.json" -o "$work/$name.fit.glb" 2>"$work/$name.fit.txt" || fail "fit $name: $(cat "$work/$name.fit.txt")"
  # Lossless: everything of the rig that torqueskin does not own comes out equal (.glb and .gltf).
  mkdir -p "$work/gltf_out"
  "$tsk" -q fit "$out/manifest.json" -o "$work/gltf_out/$name.fit.gltf" 2>"$work/$name.fit.txt" || fail "fit $name to .gltf: $(cat "$work/$name.fit.txt")"
  python3 "$src/tests/cli/check_lossless.py" "$data/$rig" "$work/$name.fit.glb" "$work/gltf_out/$name.fit.gltf" || fail "$name: the fitted asset lost or changed rig data"
  "$tsk" -q pose "$work/$name.fit.glb" --pose "$out/heldout/003.glb" --torque 25 -o "$work/$name.posed.glb" 2>"$work/$name.pose.txt" ||
    fail "pose $name: $(cat "$work/$name.pose.txt")"
  "$tsk" eval "$out/manifest.json" --heldout "$out/heldout.json" --format json >"$work/$name.eval.json" 2>"$work/$name.eval.txt" ||
    fail "eval $name: $(cat "$work/$name.eval.txt")"
  ratio=$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print([m["ratio_to_lbs"] for m in j["methods"] if m["method"]=="f_r deg 2, f_s deg 2"][0])' "$work/$name.eval.json")
  report+="$name: held-out MSE / LBS = $ratio"$'\n'
  python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) <= 0.05 else 1)' "$ratio" || fail "$name: torque model MSE / LBS = $ratio > 0.05"
  lint_args=()
  [ -n "$ignore" ] && lint_args=(--ignore "$ignore")
  "$tsk" lint "$work/$name.fit.glb" "${lint_args[@]}" >"$work/$name.lint.txt" 2>&1 || fail "lint $name: $(tail -5 "$work/$name.lint.txt")"
done
printf '%s' "$report"
echo "PASS"
