#!/usr/bin/env bash
# CTest cli_threejs_load: a viewer without TSK_torque_skinning loads the animated asset (issue 17).
#
#   threejs_load.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# The fitted arm with torque tracks (KHR_animation_pointer channels in extensionsUsed, not required:
# make_torque_track.py, per the issue's contract), as written and after `gltf-transform copy` with the
# project's plugin, and `torqueskin torque`'s output for the arm's clip curl_10kg: three.js' GLTFLoader (npm `three`, pinned below; GLTFLoader.parse in Node,
# threejs_load.mjs) parses it without an error, lists the clips, and has the skinned mesh with its
# skeleton; the clips play. The Khronos glTF-Validator reports no error and no warning.
#
# Tools: SCRATCH_DIR/../npm, as the other npm-using tests (installed here when missing, pinned, under
# the lock gltf_transform_pipeline.sh and schema_and_validator.sh use).
set -uo pipefail
TSK=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK" || exit 1
TOOLS=$(cd "$WORK/.." && pwd)
NPMDIR="$TOOLS/npm"
THREE_VERSION=0.187.0
CLI_VERSION=4.5.1
VALIDATOR_VERSION=2.0.0-dev.3.10
HERE="$SRC/tests/cli"
CONFIG="$SRC/tools/gltf-transform/gltf-transform.config.mjs"
GT="$NPMDIR/node_modules/.bin/gltf-transform"

FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}
die() {
  echo "FAIL: $*"
  exit 1
}

command -v node >/dev/null || die "node is not installed (Node 20 + npm are needed for three.js)"
[ -x "$TSK" ] || die "$TSK does not exist"
exec 9>"$TOOLS/.schema_and_validator.lock"
flock 9 2>/dev/null || true
version_of() { node -e "try{console.log(require('$NPMDIR/node_modules/$1/package.json').version)}catch(e){}" 2>/dev/null; }
want=()
[ "$(version_of three)" = $THREE_VERSION ] || want+=("three@$THREE_VERSION")
[ "$(version_of @gltf-transform/cli)" = $CLI_VERSION ] || want+=("@gltf-transform/cli@$CLI_VERSION")
[ "$(version_of gltf-validator)" = $VALIDATOR_VERSION ] || want+=("gltf-validator@$VALIDATOR_VERSION")
if [ ${#want[@]} -gt 0 ]; then
  echo "installing ${want[*]} into $NPMDIR"
  mkdir -p "$NPMDIR"
  npm install --prefix "$NPMDIR" --no-audit --no-fund --silent --save-exact "${want[@]}" ||
    die "npm install ${want[*]} failed (is the npm registry reachable?)"
fi
flock -u 9 2>/dev/null || true
unset GLTF_TRANSFORM_CLI

# The asset and the clips it must list.
"$TSK" -q fit "$SRC/samples/arm/manifest.json" -o "$WORK/fitted.glb" || die "fit of samples/arm"
python3 "$HERE/make_torque_track.py" "$WORK/fitted.glb" "$WORK/tracks.glb" || die "adding torque tracks"
"$GT" copy "$WORK/tracks.glb" "$WORK/tracks_copy.glb" --config "$CONFIG" >"$WORK/copy.log" 2>&1 || fail "gltf-transform copy: $(tail -3 "$WORK/copy.log")"
cases=("tracks.glb curl hold swing creep" "tracks_copy.glb curl hold swing creep")
if "$TSK" -q torque "$WORK/fitted.glb" --animation curl_10kg --payload 10@wrist -o "$WORK/curl_10kg.glb" 2>"$WORK/torque.log"; then
  cases+=("curl_10kg.glb curl_10kg")
else
  fail "torqueskin torque on the fitted arm: $(tail -3 "$WORK/torque.log")"
fi

for c in "${cases[@]}"; do
  set -- $c
  f="$WORK/$1"
  shift
  echo
  echo "== $(basename "$f")"
  python3 - "$HERE" "$f" <<'PY' || fail "$(basename "$f"): KHR_animation_pointer is not in extensionsUsed only, or no pointer channel"
import sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import Asset
j = Asset(sys.argv[2]).json
pointers = [c for a in j.get("animations", []) for c in a["channels"] if c["target"].get("path") == "pointer"]
ok = "KHR_animation_pointer" in j.get("extensionsUsed", []) and "KHR_animation_pointer" not in j.get("extensionsRequired", []) and pointers
print(f"{len(pointers)} pointer channel(s); extensionsUsed {j.get('extensionsUsed')}, extensionsRequired {j.get('extensionsRequired', [])}")
sys.exit(0 if ok else 1)
PY
  node "$HERE/threejs_load.mjs" --modules "$NPMDIR" "$f" "$@" || fail "$(basename "$f"): three.js GLTFLoader"
  node "$HERE/run_gltf_validator.mjs" --modules "$NPMDIR" "$f" >"$f.validator" 2>&1 ||
    fail "$(basename "$f"): glTF-Validator: $(grep -E 'ERROR|WARNING' "$f.validator" | head -3)"
  tail -1 "$f.validator"
done

echo
if [ "$FAILURES" -gt 0 ]; then
  echo "threejs_load: $FAILURES check(s) failed"
  exit 1
fi
echo "threejs_load: all checks passed"
