#!/usr/bin/env bash
# `pose --animation`: a clip's joint and torque channels (KHR_animation_pointer) sampled at a time give
# byte for byte what `pose --pose P --torque T` gives for the pose and torque the clip holds there,
# computed independently (tests/cli/lib/animation_clip.py), for STEP, LINEAR and CUBICSPLINE tracks;
# --frames writes the sequence with deterministic names; bad clips and options are refused, and lint
# reports an error exactly where the loader refuses. Also the extension's `value`.
# Args: TORQUESKIN SOURCE_DIR SCRATCH_DIR.
source "$(dirname "$0")/cli_test_common.sh"
clip_py="$src/tests/cli/lib/animation_clip.py"
expect_error() {  # expect_error CODE PATTERN -- command...
  local code="$1" pattern="$2"
  shift 3
  "$@" > "$scratch/out.txt" 2> "$scratch/err.txt"
  local rc=$?
  checked=$((checked + 1))
  [ "$rc" = "$code" ] || fail "expected exit $code, got $rc from: $* ($(cat "$scratch/err.txt"))"
  grep -q -- "$pattern" "$scratch/err.txt" || fail "expected '$pattern' in the error of: $* (got: $(cat "$scratch/err.txt"))"
  if grep -Eq "$library_text" "$scratch/err.txt"; then fail "library text in the error of: $*"; fi
}

tiny_arm "$scratch/fitted.glb"
python3 "$clip_py" add "$scratch/fitted.glb" "$scratch/anim.glb" || { echo "FAIL: adding the clips" >&2; exit 1; }

# 1. Each interpolation, inside key intervals, on a key, and clamped outside the clip.
for clip in linear step cubic; do
  for t in 0.37 1 1.62 -1 5; do
    torque=$(python3 "$clip_py" sample "$scratch/anim.glb" "$clip" "$t" "$scratch/pose.gltf") || fail "sampling $clip at $t"
    "$bin" -q pose "$scratch/anim.glb" --pose "$scratch/pose.gltf" --torque "$torque" -o "$scratch/expect.glb" || fail "pose --pose ($clip, $t)"
    "$bin" -q pose "$scratch/anim.glb" --animation "$clip" --time "$t" -o "$scratch/got.glb" || fail "pose --animation $clip --time $t"
    checked=$((checked + 1))
    cmp -s "$scratch/expect.glb" "$scratch/got.glb" || fail "$clip at $t s: --animation differs from --pose with torque $torque"
  done
done
# The clip's torque matters: a clip time whose torque differs gives a different mesh.
"$bin" -q pose "$scratch/anim.glb" --animation linear --time 0.5 -o "$scratch/a.glb"
"$bin" -q pose "$scratch/anim.glb" --animation linear --time 0.5 --torque 0 -o "$scratch/b.glb"
checked=$((checked + 1))
cmp -s "$scratch/a.glb" "$scratch/b.glb" && fail "--animation ignores the clip's torque (same mesh as --torque 0)"
# --torque overrides the clip's torque; by index as by name.
python3 "$clip_py" sample "$scratch/anim.glb" linear 0.5 "$scratch/pose.gltf" > /dev/null
"$bin" -q pose "$scratch/anim.glb" --pose "$scratch/pose.gltf" --torque 0 -o "$scratch/expect.glb"
checked=$((checked + 1))
cmp -s "$scratch/b.glb" "$scratch/expect.glb" || fail "--torque does not override the clip's torque"
"$bin" -q pose "$scratch/anim.glb" --animation 0 --time 0.5 -o "$scratch/c.glb"
checked=$((checked + 1))
cmp -s "$scratch/a.glb" "$scratch/c.glb" || fail "--animation 0 differs from --animation linear"

# 2. --frames: count, names, each frame the same as --time; an existing folder is reused.
"$bin" -q pose "$scratch/anim.glb" --animation cubic --frames 0:2:0.5 -o "$scratch/frames" || fail "pose --frames"
names=$(cd "$scratch/frames" && ls | tr '\n' ' ')
checked=$((checked + 1))
[ "$names" = "frame_0000.glb frame_0001.glb frame_0002.glb frame_0003.glb frame_0004.glb " ] || fail "--frames 0:2:0.5 wrote: $names"
"$bin" -q pose "$scratch/anim.glb" --animation cubic --time 1.5 -o "$scratch/t15.glb"
checked=$((checked + 1))
cmp -s "$scratch/t15.glb" "$scratch/frames/frame_0003.glb" || fail "frame_0003 (1.5 s) differs from --time 1.5"
"$bin" -q pose "$scratch/anim.glb" --animation cubic --frames 0:2:0.5 -o "$scratch/frames2/" || fail "pose --frames into DIR/"
checked=$((checked + 1))
diff -r "$scratch/frames" "$scratch/frames2" > /dev/null || fail "two --frames runs differ"
ls "$scratch/frames" | grep -q tmp && fail "temporaries left in the frames folder"

# 3. Bad options and clips.
expect_error 1 "'linear' (0), 'step' (1), 'cubic' (2)" -- "$bin" pose "$scratch/anim.glb" --animation walk --time 0 -o "$scratch/x.glb"
python3 "$clip_py" strip "$scratch/fitted.glb" "$scratch/noclips.glb" || fail "stripping the clips"
expect_error 1 "has no animations" -- "$bin" pose "$scratch/noclips.glb" --animation 0 --time 0 -o "$scratch/x.glb"
expect_error 2 "STEP must be greater than 0" -- "$bin" pose "$scratch/anim.glb" --animation linear --frames 0:1:0 -o "$scratch/fr"
expect_error 2 "STEP must be greater than 0" -- "$bin" pose "$scratch/anim.glb" --animation linear --frames 0:1:-1 -o "$scratch/fr"
expect_error 2 "more than 100000 frames" -- "$bin" pose "$scratch/anim.glb" --animation linear --frames 0:1000:0.001 -o "$scratch/fr"
expect_error 2 "A:B:STEP" -- "$bin" pose "$scratch/anim.glb" --animation linear --frames 0:nan:1 -o "$scratch/fr"
expect_error 2 "not a folder" -- "$bin" pose "$scratch/anim.glb" --animation linear --frames 0:1:0.5 -o "$scratch/t15.glb"
expect_error 2 "needs --time" -- "$bin" pose "$scratch/anim.glb" --animation linear -o "$scratch/x.glb"
expect_error 2 "not both" -- "$bin" pose "$scratch/anim.glb" --animation linear --time 0 --frames 0:1:1 -o "$scratch/x.glb"
expect_error 2 "not both" -- "$bin" pose "$scratch/anim.glb" --pose "$scratch/pose.gltf" --animation linear --time 0 -o "$scratch/x.glb"
expect_error 2 "give --pose POSE_FILE or --animation" -- "$bin" pose "$scratch/anim.glb" -o "$scratch/x.glb"
expect_error 2 "finite" -- "$bin" pose "$scratch/anim.glb" --animation linear --time inf -o "$scratch/x.glb"
expect_error 2 "must end in .glb or .gltf" -- "$bin" pose "$scratch/anim.glb" --animation linear --time 0 -o "$scratch/x.obj"
expect_error 2 "is an input" -- "$bin" pose "$scratch/anim.glb" --animation linear --time 0 -o "$scratch/anim.glb"

# 4. Broken clips: the loader refuses with the code, the clip's pointer and the file, and lint reports
#    the same code as an error (lint error <=> load refuses).
for case in pointer_channel:TSK_ANIMATION_POINTER_TARGET torque_range:TSK_ANIMATION_TORQUE_RANGE weights:TSK_ANIMATION_MORPH_WEIGHTS \
  torque_output:TSK_ANIMATION_TORQUE_OUTPUT; do
  name=${case%%:*}
  code=${case#*:}
  python3 "$clip_py" bad "$scratch/anim.glb" "$name" "$scratch/bad_$name.glb" || fail "making bad case $name"
  expect_error 1 "$code" -- "$bin" pose "$scratch/bad_$name.glb" --animation linear --time 0 -o "$scratch/x.glb"
  grep -q "bad_$name.glb: /animations/0/" "$scratch/err.txt" || fail "$name: the error names no file and /animations/0/...: $(cat "$scratch/err.txt")"
  "$bin" lint "$scratch/bad_$name.glb" > "$scratch/lint.txt" 2>&1
  rc=$?
  checked=$((checked + 1))
  [ "$rc" = 1 ] || fail "$name: lint exits $rc, expected 1"
  grep -q "$code" "$scratch/lint.txt" || fail "$name: lint does not report $code: $(head -20 "$scratch/lint.txt")"
done
# The valid clips lint clean: no error, no warning.
"$bin" lint --fail-on warning "$scratch/anim.glb" > "$scratch/lint.txt" 2>&1 || fail "lint of the animated arm: $(cat "$scratch/lint.txt")"
checked=$((checked + 1))

# The Khronos glTF-Validator (installed by cli_schema_and_validator into build/tests/npm) accepts the
# animated asset with no error and no warning (KHR_animation_pointer in extensionsUsed only).
npm_dir="$scratch/../npm"
if command -v node > /dev/null && [ -d "$npm_dir/node_modules/gltf-validator" ]; then
  node "$src/tests/cli/run_gltf_validator.mjs" --modules "$npm_dir" "$scratch/anim.glb" > "$scratch/validator.txt" 2>&1 ||
    fail "the Khronos validator reports errors or warnings on the animated arm: $(grep -v INFO "$scratch/validator.txt")"
  checked=$((checked + 1))
  python3 -c 'import json, sys; sys.path.insert(0, sys.argv[1]); import animation_clip as a; d, _ = a.read_glb(sys.argv[2]); assert "KHR_animation_pointer" in d["extensionsUsed"] and "KHR_animation_pointer" not in d.get("extensionsRequired", [])' \
    "$src/tests/cli/lib" "$scratch/anim.glb" || fail "KHR_animation_pointer is not in extensionsUsed only"
else
  echo "note: gltf-validator not installed in $npm_dir (cli_schema_and_validator installs it); validator check skipped"
fi

# 5. The extension's `value`: the torque without --torque; absent, the minimum (today's default).
python3 -c '
import sys; sys.path.insert(0, sys.argv[1])
import animation_clip as a
doc, b = a.read_glb(sys.argv[2]); e = a.ext_node(doc)
doc["nodes"][e]["extensions"][a.EXT]["torque"]["value"] = 25.0
a.write_glb(sys.argv[3], doc, b)' "$src/tests/cli/lib" "$scratch/fitted.glb" "$scratch/valued.glb" || fail "adding value"
"$bin" -q pose "$scratch/valued.glb" --pose "$scratch/arm/heldout/003.glb" -o "$scratch/v.glb" 2> "$scratch/err.txt" || fail "pose with value"
grep -q "takes its value 25" "$scratch/err.txt" || fail "pose does not say it takes the value: $(cat "$scratch/err.txt")"
"$bin" -q pose "$scratch/valued.glb" --pose "$scratch/arm/heldout/003.glb" --torque 25 -o "$scratch/v25.glb"
checked=$((checked + 1))
cmp -s "$scratch/v.glb" "$scratch/v25.glb" || fail "value 25 differs from --torque 25"
min=$(python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); import animation_clip as a; d, _ = a.read_glb(sys.argv[2]); print(repr(d["nodes"][a.ext_node(d)]["extensions"][a.EXT]["torque"]["min"]))' "$src/tests/cli/lib" "$scratch/fitted.glb")
"$bin" -q pose "$scratch/fitted.glb" --pose "$scratch/arm/heldout/003.glb" -o "$scratch/m.glb" 2> "$scratch/err.txt" || fail "pose without --torque"
grep -q "takes its minimum" "$scratch/err.txt" || fail "pose does not say it takes the minimum: $(cat "$scratch/err.txt")"
"$bin" -q pose "$scratch/fitted.glb" --pose "$scratch/arm/heldout/003.glb" --torque "$min" -o "$scratch/m0.glb"
checked=$((checked + 1))
cmp -s "$scratch/m.glb" "$scratch/m0.glb" || fail "no --torque differs from --torque min ($min)"

echo "pose_animation: $checked checks, status $status"
exit "$status"
