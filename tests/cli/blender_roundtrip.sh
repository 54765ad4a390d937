#!/usr/bin/env bash
# CTest cli_blender_roundtrip: the Blender add-on tools/blender/tsk_torque_skinning keeps
# TSK_torque_skinning through Blender's glTF import and export, and refuses when the mesh changed.
#
#   blender_roundtrip.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# samples/arm (fitted as `torqueskin fit` picks) and samples/leg (--formulation paper: node references in
# predictors.frames too) are fitted, then run through real Blender (headless, factory startup, the add-on
# enabled from SOURCE_DIR/tools/blender):
#   (a) arm: import -> save .blend -> (new Blender process) open .blend -> export: the extension survives a
#       .blend save; leg: import -> export; the arm's export imported and exported once more; the arm
#       through the add-on installed from a zip (Blender's Preferences operators), exported as .gltf + .bin;
#   (b) each export: `torqueskin lint` reports 0 errors and 0 warnings; the Khronos glTF-Validator 0 errors
#       and no warning but NODE_SKINNED_MESH_NON_ROOT (Blender's exporter parents the skinned mesh to the
#       armature node, add-on or not); the extension is the fitted one (same values, references naming the same nodes,
#       accessors with identical bytes: tests/cli/blender_compare.py same-model);
#   (c) `torqueskin pose` of the fitted asset and of the export at an example pose and mid torque give
#       the same positions within 1e-6 of the bounding-box diagonal;
#   (d) import with "Merge Vertices" -> export fails with the add-on's message, and writes no file; with the
#       add-on's "On mismatch: Drop the extension" it exports, without the extension;
#   (e) a vertex moved in Blender (a .blend edit) -> export refused; a referenced bone renamed -> refused;
#   (f) without the add-on, Blender's export drops the extension (the documented behaviour it fixes);
#   (g) torque tracks (issue 17's KHR_animation_pointer channels, tests/cli/make_torque_track.py: LINEAR,
#       STEP and CUBICSPLINE clips), which Blender's importer drops, on the arm and on a two-channel model
#       (layout version 2, tests/cli/make_two_channel_set.py): import -> export keeps the extension
#       (checks (b), (c)) and every track, in its clip, pointing at the node's new index, with the same
#       keys (tests/cli/check_torque_track.py); the arm's clips played twice as slowly in Blender -> export
#       refused (the tracks would no longer match the clips' time).
# ctest label blender. Without a `blender` command: skipped (exit 77, ctest's SKIP_RETURN_CODE), and a
# failure instead when TSK_REQUIRE_BLENDER=1 (tools/dev/test.sh installs Blender and sets it) or, when that
# is unset, TSK_REQUIRE_SHARED_DATA=1 (set by .ci/run): CI fails rather than skips.
set -u -o pipefail
export PYTHONDONTWRITEBYTECODE=1  # no __pycache__ in the source tree
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
status=0
fail() { echo "FAIL: $*" >&2; status=1; }
die() { echo "FAIL: $*" >&2; exit 1; }
started=$(date +%s.%N)

BLENDER=${BLENDER:-blender}
if ! command -v "$BLENDER" >/dev/null; then
  # CI: tools/dev/test.sh sets TSK_REQUIRE_BLENDER=1; .ci/run's TSK_REQUIRE_SHARED_DATA=1 implies it too.
  [ "${TSK_REQUIRE_BLENDER:-${TSK_REQUIRE_SHARED_DATA:-0}}" = 1 ] &&
    die "no '$BLENDER' command, and TSK_REQUIRE_BLENDER=1 (or TSK_REQUIRE_SHARED_DATA=1, as CI sets) requires it (Debian: apt-get install blender python3-numpy; tools/dev/test.sh does)"
  echo "SKIP: no '$BLENDER' command (Debian: apt-get install blender python3-numpy)"
  exit 77
fi
echo "blender: $("$BLENDER" --version 2>/dev/null | head -1)"
addon="$src/tools/blender"
driver="$src/tests/cli/blender_roundtrip.py"
cmp_py="$src/tests/cli/blender_compare.py"
[ -f "$addon/tsk_torque_skinning/__init__.py" ] || die "no add-on at $addon/tsk_torque_skinning"

# run_blender ADDON_DIR|zip:FILE.zip|none STEP ARGS... (tests/cli/blender_roundtrip.py): one headless Blender
# run, its output in $work/blender_N.log ($last_log).
runs=0
run_blender() {
  runs=$((runs + 1))
  local log="$work/blender_$runs.log"
  echo "+ blender $*" > "$log"
  "$BLENDER" -b --factory-startup --python-exit-code 1 --python "$driver" -- "$@" >> "$log" 2>&1
  local rc=$?
  last_log=$log
  return $rc
}

# The Khronos validator (npm gltf-validator), installed once beside the scratch folder as the other
# validator tests do (tools/dev/test.sh prepares it).
tools=$(cd "$work/.." && pwd)
npmdir="$tools/npm"
exec 9>"$tools/.schema_and_validator.lock"
flock 9 2>/dev/null || true
if [ ! -d "$npmdir/node_modules/gltf-validator" ]; then
  mkdir -p "$npmdir" && (cd "$npmdir" && npm install gltf-validator@2.0.0-dev.3.10 --no-audit --no-fund --silent) ||
    die "npm install gltf-validator failed"
fi
flock -u 9 2>/dev/null || true

# checks_of FITTED EXPORTED POSE TORQUE: (b) and (c) on one export.
checks_of() {
  local fitted=$1 out=$2 pose=$3 torque=$4 name
  name=$(basename "${out%.gl*}")
  [ -f "$out" ] || { fail "$out was not written"; return; }
  python3 "$cmp_py" same-model "$fitted" "$out" || fail "$out: the extension is not the fitted one"
  if "$tsk" lint --fail-on warning "$out" > "$work/$name.lint" 2>&1; then
    grep -q ": passed: 0 errors, 0 warnings" "$work/$name.lint" || fail "lint $out: $(cat "$work/$name.lint")"
    echo "ok   lint: $(cat "$work/$name.lint")"
  else
    fail "torqueskin lint $out: $(cat "$work/$name.lint")"
  fi
  # 0 errors; the one warning allowed is Blender's own NODE_SKINNED_MESH_NON_ROOT (its exporter parents
  # the skinned mesh to the armature node, with or without the add-on; glTF ignores that parent).
  node "$src/tests/cli/run_gltf_validator.mjs" --modules "$npmdir" "$out" > "$work/$name.validator" 2>&1
  rc=$?
  if [ $rc -ge 2 ] || ! grep -q "glTF-Validator .*: 0 errors" "$work/$name.validator"; then
    fail "glTF-Validator on $out (exit $rc): $(grep -v ' INFO ' "$work/$name.validator")"
  elif grep " WARNING " "$work/$name.validator" | grep -vq " WARNING NODE_SKINNED_MESH_NON_ROOT "; then
    fail "glTF-Validator warnings on $out: $(grep ' WARNING ' "$work/$name.validator")"
  else
    echo "ok   $(grep -o "[^/]*: glTF-Validator .*" "$work/$name.validator")$(grep -q ' WARNING NODE_SKINNED_MESH_NON_ROOT' "$work/$name.validator" && echo ' (the warning: NODE_SKINNED_MESH_NON_ROOT)')"
  fi
  "$tsk" -q pose "$fitted" --pose "$pose" --torque "$torque" -o "$work/${name}_posed_fitted.glb" ||
    { fail "torqueskin pose $fitted"; return; }
  "$tsk" -q pose "$out" --pose "$pose" --torque "$torque" -o "$work/${name}_posed.glb" ||
    { fail "torqueskin pose $out"; return; }
  python3 "$cmp_py" posed "$work/${name}_posed_fitted.glb" "$work/${name}_posed.glb" 1e-6 ||
    fail "$out posed at $(basename "$pose"), torque $torque, differs from the fitted asset"
}

mid_torque() { python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); t=[e["torque"] for e in m["examples"]]; print((min(t)+max(t))/2)' "$1"; }

# --- fit ---------------------------------------------------------------------------------------------------
"$tsk" -q fit "$src/samples/arm/manifest.json" -o "$work/arm_fitted.glb" || die "fit samples/arm"
"$tsk" -q fit "$src/samples/leg/manifest.json" --formulation paper -o "$work/leg_fitted.glb" || die "fit samples/leg"
arm_pose="$src/samples/arm/examples/007.glb"; arm_torque=$(mid_torque "$src/samples/arm/manifest.json")
leg_pose="$src/samples/leg/examples/007.glb"; leg_torque=$(mid_torque "$src/samples/leg/manifest.json")
fitted_at=$(date +%s.%N)

# --- (a)-(c) round trips with the add-on ----------------------------------------------------------------------
echo "== (a) arm: import, save .blend, open it in a new Blender, export"
if run_blender "$addon" import "$work/arm_fitted.glb" "$work/arm.blend" && run_blender "$addon" export "$work/arm.blend" "$work/arm_blender.glb"; then
  grep -q "extension written back" "$last_log" || fail "no 'extension written back' line in $last_log"
  echo "ok   $(grep -o "Blender moved the bind positions by at most [^;]*" "$last_log") (the fitted values were put back)"
  checks_of "$work/arm_fitted.glb" "$work/arm_blender.glb" "$arm_pose" "$arm_torque"
else
  fail "arm import/export with the add-on: $(tail -5 "$last_log")"
fi
echo "== (a) arm, second generation: Blender's export imported and exported again"
if run_blender "$addon" roundtrip "$work/arm_blender.glb" "$work/arm_blender2.glb"; then
  checks_of "$work/arm_fitted.glb" "$work/arm_blender2.glb" "$arm_pose" "$arm_torque"
else
  fail "arm second round trip: $(tail -5 "$last_log")"
fi
echo "== (a) leg (paper formulation): import, export"
if run_blender "$addon" roundtrip "$work/leg_fitted.glb" "$work/leg_blender.glb"; then
  checks_of "$work/leg_fitted.glb" "$work/leg_blender.glb" "$leg_pose" "$leg_torque"
else
  fail "leg import/export with the add-on: $(tail -5 "$last_log")"
fi

echo "== (a) arm through the add-on installed from a zip (Preferences > Install), exported as .gltf + .bin"
python3 -c 'import sys, zipfile, pathlib
root = pathlib.Path(sys.argv[1])
with zipfile.ZipFile(sys.argv[2], "w") as z:
    for f in sorted((root / "tsk_torque_skinning").rglob("*.py")):
        z.write(f, f.relative_to(root))' "$addon" "$work/tsk_torque_skinning.zip" || fail "cannot zip the add-on"
mkdir -p "$work/gltf_out"
if BLENDER_USER_SCRIPTS="$work/user_scripts" BLENDER_USER_CONFIG="$work/user_config" \
    run_blender "zip:$work/tsk_torque_skinning.zip" roundtrip "$work/arm_fitted.glb" "$work/gltf_out/arm_blender_separate.gltf"; then
  [ -f "$work/user_scripts/addons/tsk_torque_skinning/__init__.py" ] || fail "the zip was not installed into BLENDER_USER_SCRIPTS"
  checks_of "$work/arm_fitted.glb" "$work/gltf_out/arm_blender_separate.gltf" "$arm_pose" "$arm_torque"
else
  fail "arm with the zip-installed add-on: $(tail -5 "$last_log")"
fi

# --- (d), (e) refusals -----------------------------------------------------------------------------------------
echo "== (d) import with Merge Vertices, export"
run_blender "$addon" roundtrip "$work/arm_fitted.glb" "$work/arm_merged.glb" merge
rc=$?
if [ $rc -ne 3 ]; then
  fail "export after a Merge Vertices import: exit $rc, expected the export to fail (3): $(tail -5 "$last_log")"
elif ! grep -q "EXPORT FAILED: .*TSK_torque_skinning: export refused, nothing written: object 'arm_mesh': .*the vertex order changed" "$last_log"; then
  fail "the refusal does not say why: $(grep -m1 'EXPORT FAILED' "$last_log")"
else
  echo "ok   refused: $(grep -o "object 'arm_mesh': not writing.*" "$last_log" | head -1 | cut -c1-220)..."
fi
grep -Eq "WARNING: object 'arm_mesh': the mesh has [0-9]+ vertices after import, the model was fitted to [0-9]+ glTF vertices" "$last_log" ||
  fail "no import-time warning about the merged vertices in $last_log"
[ -e "$work/arm_merged.glb" ] && fail "the refused export wrote $work/arm_merged.glb"
if run_blender "$addon" roundtrip "$work/arm_fitted.glb" "$work/arm_merged_drop.glb" merge drop; then
  python3 "$cmp_py" no-extension "$work/arm_merged_drop.glb" || fail "'Drop the extension' kept it"
  grep -q "exporting WITHOUT the extension" "$last_log" || fail "no error logged when dropping: $last_log"
else
  fail "'On mismatch: Drop the extension' did not export: $(tail -5 "$last_log")"
fi
echo "== (e) one vertex moved in Blender, export"
run_blender "$addon" edit "$work/arm.blend" "$work/arm_edited.blend" || fail "edit step: $(tail -5 "$last_log")"
run_blender "$addon" export "$work/arm_edited.blend" "$work/arm_edited.glb"
rc=$?
if [ $rc -ne 3 ] || ! grep -q "EXPORT FAILED: .*: 1 vertex position(s) differ from the fitted mesh" "$last_log"; then
  fail "export of an edited mesh: exit $rc, expected a refusal naming 1 moved vertex: $(grep -m1 'EXPORT FAILED' "$last_log")"
else
  echo "ok   refused: $(grep -o "1 vertex position(s) differ[^:]*" "$last_log" | head -1)"
fi

echo "== (e) a bone renamed in Blender, export"
run_blender "$addon" rename-bone "$work/arm.blend" "$work/arm_renamed.blend" elbow elbow_renamed || fail "rename step: $(tail -5 "$last_log")"
run_blender "$addon" export "$work/arm_renamed.blend" "$work/arm_renamed.glb"
rc=$?
if [ $rc -ne 3 ] || ! grep -q "EXPORT FAILED: .*the skin's joints are \[.*'elbow_renamed'.*\], the model was fitted with \[.*'elbow'.*\]" "$last_log"; then
  fail "export after renaming a bone: exit $rc, expected a refusal naming the joints: $(grep -m1 'EXPORT FAILED' "$last_log")"
else
  echo "ok   refused: $(grep -o "the skin's joints are [^:]*" "$last_log" | head -1)"
fi

# --- (g) torque tracks, layout version 2 ------------------------------------------------------------------------
echo "== (g) arm with torque tracks, and a two-channel model (layout version 2) with them: import, export"
python3 "$src/tests/cli/make_torque_track.py" "$work/arm_fitted.glb" "$work/arm_tracks.glb" --value || fail "adding torque tracks to the arm"
python3 "$src/tests/cli/make_two_channel_set.py" "$src/samples/arm" "$work/two_channel_set" || fail "making the two-channel set"
"$tsk" -q fit "$work/two_channel_set/manifest.json" -o "$work/two_fitted.glb" || fail "fit of the two-channel set"
python3 "$src/tests/cli/make_torque_track.py" "$work/two_fitted.glb" "$work/two_tracks.glb" --value || fail "adding torque tracks to the two-channel model"
two_torque=$(python3 -c 'import json,sys; e=json.load(open(sys.argv[1]))["examples"][7]["torque"]; print(",".join(f"{k}={v:g}" for k, v in e.items()))' "$work/two_channel_set/manifest.json")
for pair in "arm_tracks:$arm_torque" "two_tracks:$two_torque"; do
  name=${pair%%:*}
  if run_blender "$addon" roundtrip "$work/$name.glb" "$work/${name}_blender.glb"; then
    grep -q "torque track(s) written back" "$last_log" || fail "$name: no 'torque track(s) written back' line in $last_log"
    checks_of "$work/$name.glb" "$work/${name}_blender.glb" "$arm_pose" "${pair#*:}"
    if python3 "$src/tests/cli/check_torque_track.py" "$work/$name.glb" "$work/${name}_blender.glb" > "$work/$name.tracks" 2>&1; then
      echo "ok   $(wc -l < "$work/$name.tracks") torque tracks kept: $(head -1 "$work/$name.tracks")"
    else
      fail "$name: torque tracks: $(tail -3 "$work/$name.tracks")"
    fi
  else
    fail "$name import/export with the add-on: $(tail -5 "$last_log")"
  fi
done

echo "== (g) the arm's clips retimed in Blender, export"
run_blender "$addon" retime "$work/arm_tracks.glb" "$work/arm_tracks_retimed.glb"
rc=$?
if [ $rc -ne 3 ] || ! grep -q "EXPORT FAILED: .*clip '[a-z]*' is exported over \[0, 6\] s, its torque track was made for \[0, 3\] s" "$last_log"; then
  fail "export of retimed clips: exit $rc, expected a refusal naming the clip's time range: $(grep -m1 'EXPORT FAILED' "$last_log")"
else
  echo "ok   refused: $(grep -o "clip '[a-z]*' is exported over [^(]*" "$last_log" | head -1)"
fi
[ -e "$work/arm_tracks_retimed.glb" ] && fail "the refused export wrote arm_tracks_retimed.glb"

# --- (f) without the add-on --------------------------------------------------------------------------------------
echo "== (f) without the add-on"
if run_blender none roundtrip "$work/arm_fitted.glb" "$work/arm_plain.glb"; then
  python3 "$cmp_py" no-extension "$work/arm_plain.glb" || fail "stock Blender kept the extension: update the README"
else
  fail "stock Blender import/export: $(tail -5 "$last_log")"
fi

ended=$(date +%s.%N)
echo "time: $(python3 -c "import sys; s,f,e=map(float,sys.argv[1:]); print(f'{e-s:.1f} s in all, fit {f-s:.1f} s, $runs Blender runs and checks {e-f:.1f} s')" "$started" "$fitted_at" "$ended")"
[ $status -eq 0 ] && echo "blender_roundtrip: all checks passed" || echo "blender_roundtrip: some checks failed"
exit $status
