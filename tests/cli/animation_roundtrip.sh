#!/usr/bin/env bash
# CTest cli_animation_roundtrip: issue 17's round trip. The torque that `torqueskin torque` writes into
# a clip survives glTF-Transform (with the project's plugin), and `torqueskin pose --animation` of the
# result gives the posed mesh that `--pose`/`--torque` give with the clip sampled by hand.
#
#   animation_roundtrip.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
#   torqueskin fit samples/arm/manifest.json -o FITTED.glb
#   torqueskin torque FITTED.glb --animation curl_10kg --payload 10@wrist -o A.glb
#   gltf-transform copy A.glb B.glb --config tools/gltf-transform/gltf-transform.config.mjs
#   for T in TIMES:
#     torqueskin pose B.glb --animation curl_10kg --time T -o P_T.glb
#     sample_clip_pose.py A.glb curl_10kg T POSE_T.gltf      -> the torque at T (independent sampling)
#     torqueskin pose A.glb --pose POSE_T.gltf --torque VALUE -o Q_T.glb
#     P_T within 1e-6 of the bounding-box diagonal of Q_T (gltf_transform_compare.py)
# Also: B keeps A's torque track (check_torque_track.py), the sampled torque varies over the clip,
# the pose moves, and `pose --animation` refuses a clip that does not exist, naming it.
#
# Tools: SCRATCH_DIR/../npm (@gltf-transform/cli, pinned; installed when missing, under the lock the
# other npm-using tests take).
set -uo pipefail
TSK=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK" || exit 1
TOOLS=$(cd "$WORK/.." && pwd)
NPMDIR="$TOOLS/npm"
CLI_VERSION=4.5.1
HERE="$SRC/tests/cli"
CONFIG="$SRC/tools/gltf-transform/gltf-transform.config.mjs"
GT="$NPMDIR/node_modules/.bin/gltf-transform"
CLIP=curl_10kg
# Key times and times between keys, the clip's ends, and past its end (clamped).
TIMES="0 0.2 0.55 1.0 1.5 1.77 2.4 3.0 3.5"

FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}
die() {
  echo "FAIL: $*"
  exit 1
}

command -v node >/dev/null || die "node is not installed (Node 20 + npm are needed for glTF-Transform)"
[ -x "$TSK" ] || die "$TSK does not exist"
exec 9>"$TOOLS/.schema_and_validator.lock"
flock 9 2>/dev/null || true
installed=$(node -e "try{console.log(require('$NPMDIR/node_modules/@gltf-transform/cli/package.json').version)}catch(e){}" 2>/dev/null)
if [ "$installed" != "$CLI_VERSION" ]; then
  echo "installing @gltf-transform/cli@$CLI_VERSION into $NPMDIR"
  mkdir -p "$NPMDIR"
  npm install --prefix "$NPMDIR" --no-audit --no-fund --silent --save-exact "@gltf-transform/cli@$CLI_VERSION" ||
    die "npm install @gltf-transform/cli@$CLI_VERSION failed (is the npm registry reachable?)"
fi
flock -u 9 2>/dev/null || true
unset GLTF_TRANSFORM_CLI

"$TSK" -q fit "$SRC/samples/arm/manifest.json" -o "$WORK/fitted.glb" || die "fit of samples/arm"
"$TSK" torque "$WORK/fitted.glb" --animation "$CLIP" --payload 10@wrist -o "$WORK/A.glb" >"$WORK/torque.log" 2>&1 ||
  die "torqueskin torque: $(tail -3 "$WORK/torque.log")"
cat "$WORK/torque.log"
"$TSK" lint --fail-on warning "$WORK/A.glb" >"$WORK/A.lint" 2>&1 || fail "torqueskin torque's output is not lint clean: $(tail -3 "$WORK/A.lint")"
"$GT" copy "$WORK/A.glb" "$WORK/B.glb" --config "$CONFIG" >"$WORK/copy.log" 2>&1 || die "gltf-transform copy: $(tail -5 "$WORK/copy.log")"
"$TSK" lint --fail-on warning "$WORK/B.glb" >"$WORK/B.lint" 2>&1 || fail "the copy is not lint clean: $(tail -3 "$WORK/B.lint")"
python3 "$HERE/check_torque_track.py" "$WORK/A.glb" "$WORK/B.glb" || fail "the copy lost or changed the torque track"

torques=()
for t in $TIMES; do
  torque=$(python3 "$HERE/sample_clip_pose.py" "$WORK/A.glb" "$CLIP" "$t" "$WORK/pose_$t.gltf") || { fail "sampling $CLIP at $t s"; continue; }
  torques+=("$torque")
  if ! "$TSK" -q pose "$WORK/B.glb" --animation "$CLIP" --time "$t" -o "$WORK/P_$t.glb" 2>"$WORK/P_$t.err"; then
    fail "pose --animation $CLIP --time $t: $(tail -3 "$WORK/P_$t.err")"
    continue
  fi
  if ! "$TSK" -q pose "$WORK/A.glb" --pose "$WORK/pose_$t.gltf" --torque "$torque" -o "$WORK/Q_$t.glb" 2>"$WORK/Q_$t.err"; then
    fail "pose --pose (sampled at $t s) --torque $torque: $(tail -3 "$WORK/Q_$t.err")"
    continue
  fi
  dev=$(python3 "$HERE/gltf_transform_compare.py" "$WORK/A.glb" "$WORK/Q_$t.glb" "$WORK/B.glb" "$WORK/P_$t.glb") ||
    fail "t = $t s: pose --animation on the copy differs from --pose/--torque on the original: $dev"
  printf 't = %-4s s  torque %-22s  %s\n' "$t" "$torque" "$dev"
done

# The test would pass on a constant torque and a still pose: make sure it does not.
python3 - "$WORK" "${torques[@]}" <<'PY' || fail "the clip's torque or pose does not vary (nothing was compared)"
import sys
values = [float(v) for v in sys.argv[2:]]
print(f"torque over the clip: {min(values):.6g} .. {max(values):.6g}")
sys.exit(0 if values and max(values) - min(values) > 1e-3 else 1)
PY
if cmp -s "$WORK/P_0.glb" "$WORK/P_1.5.glb"; then fail "pose --animation gives the same mesh at 0 s and 1.5 s"; fi

# A clip that does not exist: a clear error naming it.
if "$TSK" -q pose "$WORK/B.glb" --animation no_such_clip --time 1 -o "$WORK/none.glb" 2>"$WORK/none.err"; then
  fail "pose --animation no_such_clip succeeded"
elif ! grep -q "no_such_clip" "$WORK/none.err"; then
  fail "pose --animation no_such_clip: the error does not name the clip: $(head -c 300 "$WORK/none.err")"
fi
[ -e "$WORK/none.glb" ] && fail "a refused pose left an output"

echo
if [ "$FAILURES" -gt 0 ]; then
  echo "animation_roundtrip: $FAILURES check(s) failed"
  exit 1
fi
echo "animation_roundtrip: all checks passed"
