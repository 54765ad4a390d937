#!/usr/bin/env bash
# CTest cli_gltf_transform_pipeline: fitted assets through the real glTF-Transform CLI
# (@gltf-transform/cli, pinned below) with the TSK_torque_skinning plugin (tools/gltf-transform/).
#
#   gltf_transform_pipeline.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# For both limb samples (fitted here), the fitted arm with torque tracks (arm_track) and a two-channel
# model with them (two_channel, layout version 2), and each command of KEPT and REFUSED, run with
# --config tools/gltf-transform/gltf-transform.config.mjs:
#   - the commands the plugin keeps the model through exit 0, and their output is lint clean
#     (`torqueskin lint --fail-on warning`), conforms (check_tsk_conformance.py), has no glTF-Validator
#     error or warning, and poses (one example pose of the sample at its mid torque) within 1e-6 of the
#     bounding-box diagonal of the fitted input's posed result; with torque tracks (issue 17's
#     KHR_animation_pointer channels, made by make_torque_track.py: LINEAR, STEP and CUBICSPLINE clips
#     on a node index that `prune` renumbers), every track is there, on the node carrying the
#     extension, giving the same torque within 1e-6 of the channel's range (check_torque_track.py);
#   - the commands that would make the model stale exit non-zero, write no output, and say what changed
#     and what to do (`torqueskin reattach`).
# Without the config the extension is dropped (glTF-Transform warns "Missing optional extension").
# Pointer channels the plugin cannot carry: one to a torque channel or node that does not exist fails
# the command naming the pointer; one to another property is removed with a warning.
# Stale assets (the extension kept, the mesh changed: tests/cli/gltf_transform_make_stale.mjs, with the
# plugin's test-only bypass) are refused by `torqueskin pose` (CPU and the GLSL runtime, whose CLI route
# packs the model with pack_gpu_blob) and `torqueskin bench`.
#
# Tools: SCRATCH_DIR/../npm holds @gltf-transform/cli and gltf-validator (tools/dev/test.sh installs
# them; installed here when missing, under the lock schema_and_validator.sh uses).
set -uo pipefail
TSK=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK" || exit 1
TOOLS=$(cd "$WORK/.." && pwd)
NPMDIR="$TOOLS/npm"
CLI_VERSION=4.5.1
VALIDATOR_VERSION=2.0.0-dev.3.10
HERE="$SRC/tests/cli"
PLUGIN="$SRC/tools/gltf-transform"
CONFIG="$PLUGIN/gltf-transform.config.mjs"
GT="$NPMDIR/node_modules/.bin/gltf-transform"
# Kept: the model survives and is valid. Refused: the command changes what the model was fitted on.
KEPT="copy dedup prune resample weld reorder unweld sparse"
REFUSED="draco meshopt optimize"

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
if [ "$installed" != "$CLI_VERSION" ] || [ ! -d "$NPMDIR/node_modules/gltf-validator" ]; then
  echo "installing @gltf-transform/cli@$CLI_VERSION into $NPMDIR"
  mkdir -p "$NPMDIR"
  npm install --prefix "$NPMDIR" --no-audit --no-fund --silent --save-exact "@gltf-transform/cli@$CLI_VERSION" "gltf-validator@$VALIDATOR_VERSION" ||
    die "npm install @gltf-transform/cli@$CLI_VERSION failed (is the npm registry reachable?)"
fi
flock -u 9 2>/dev/null || true
echo "node $(node --version), $("$GT" --version 2>/dev/null | tail -1 | sed 's/^/gltf-transform /')"
# The plugin builds its classes on the CLI's own core (src/resolve.mjs): for the CLI runs it finds it
# from the running script, as for a user; the API script below is told where the CLI is.
unset GLTF_TRANSFORM_CLI

now() { date +%s%N; }

for sample in arm leg arm_track two_channel; do
  w="$WORK/$sample"
  mkdir -p "$w"
  echo
  echo "== $sample"
  case $sample in
    arm | leg) manifest="$SRC/samples/$sample/manifest.json" ;;
    arm_track) manifest="$SRC/samples/arm/manifest.json" ;;
    two_channel)
      manifest="$w/set/manifest.json"
      python3 "$HERE/make_two_channel_set.py" "$SRC/samples/arm" "$w/set" || { fail "$sample: making the two-channel set"; continue; }
      ;;
  esac
  "$TSK" -q fit "$manifest" -o "$w/fitted.glb" || { fail "$sample: fit"; continue; }
  tracks=0
  if [ "$sample" = arm_track ] || [ "$sample" = two_channel ]; then
    tracks=1
    mv "$w/fitted.glb" "$w/fitted_only.glb"
    python3 "$HERE/make_torque_track.py" "$w/fitted_only.glb" "$w/fitted.glb" --lead-node --value || { fail "$sample: adding torque tracks"; continue; }
    "$TSK" lint --fail-on warning "$w/fitted.glb" >"$w/fitted.lint" 2>&1 || fail "$sample: the input with tracks is not lint clean: $(tail -3 "$w/fitted.lint")"
  fi
  # One example pose at the mid torque of the (first channel's) trained range; `--torque` as the CLI
  # takes it: a number, or JOINT=VALUE,... for several channels.
  read -r pose torque < <(python3 - "$manifest" <<'PY'
import json, os, sys
m = json.load(open(sys.argv[1]))
first = m["torque"] if "torque" in m else m["torques"][0]
mid = (first["min"] + first["max"]) / 2
value = lambda e: e["torque"] if "torque" in m else e["torque"][first["joint"]]
e = min(m["examples"], key=lambda e: abs(value(e) - mid))
t = e["torque"] if "torque" in m else ",".join(f"{j}={v:g}" for j, v in e["torque"].items())
print(os.path.join(os.path.dirname(sys.argv[1]), e["file"]), t)
PY
  )
  echo "pose $pose at torque $torque"
  "$TSK" -q pose "$w/fitted.glb" --pose "$pose" --torque "$torque" -o "$w/posed_fitted.glb" || { fail "$sample: pose of the fitted asset"; continue; }
  in_bytes=$(stat -c %s "$w/fitted.glb")

  for cmd in $KEPT $REFUSED; do
    out="$w/$cmd.glb"
    t0=$(now)
    "$GT" "$cmd" "$w/fitted.glb" "$out" --config "$CONFIG" >"$w/$cmd.log" 2>&1
    rc=$?
    secs=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
    if [[ " $KEPT " == *" $cmd "* ]]; then
      if [ $rc -ne 0 ]; then
        fail "$sample $cmd: exit $rc (expected 0): $(tail -5 "$w/$cmd.log")"
        continue
      fi
      "$TSK" lint --fail-on warning "$out" >"$w/$cmd.lint" 2>&1 || fail "$sample $cmd: lint: $(tail -3 "$w/$cmd.lint")"
      # (check_tsk_conformance.py knows layout version 1 only)
      if [ "$sample" != two_channel ]; then
        python3 "$HERE/check_tsk_conformance.py" "$out" >"$w/$cmd.conf" 2>&1 || fail "$sample $cmd: conformance: $(tail -3 "$w/$cmd.conf")"
      fi
      if [ $tracks = 1 ]; then
        python3 "$HERE/check_torque_track.py" "$w/fitted.glb" "$out" >"$w/$cmd.tracks" 2>&1 || fail "$sample $cmd: torque tracks: $(tail -3 "$w/$cmd.tracks")"
      fi
      node "$HERE/run_gltf_validator.mjs" --modules "$NPMDIR" "$out" >"$w/$cmd.validator" 2>&1 ||
        fail "$sample $cmd: glTF-Validator: $(grep -E 'ERROR|WARNING' "$w/$cmd.validator" | head -3)"
      if "$TSK" -q pose "$out" --pose "$pose" --torque "$torque" -o "$w/posed_$cmd.glb" 2>"$w/$cmd.pose"; then
        dev=$(python3 "$HERE/gltf_transform_compare.py" "$w/fitted.glb" "$w/posed_fitted.glb" "$out" "$w/posed_$cmd.glb") ||
          fail "$sample $cmd: posed result differs: $dev"
      else
        fail "$sample $cmd: pose: $(cat "$w/$cmd.pose")"
        dev="-"
      fi
      printf '%-8s kept    %5.1f s  %8d -> %8d bytes  %s%s\n' "$cmd" "$secs" "$in_bytes" "$(stat -c %s "$out")" "$dev" \
        "$([ $tracks = 1 ] && [ -s "$w/$cmd.tracks" ] && awk '{ n++; if ($NF + 0 > m) m = $NF + 0 } END { printf "; %d torque tracks, max deviation %g", n, m }' "$w/$cmd.tracks")"
    else
      if [ $rc -eq 0 ]; then
        fail "$sample $cmd: exit 0, expected a refusal (the model would be stale)"
        continue
      fi
      [ -e "$out" ] && fail "$sample $cmd: a refused command left $out"
      grep -q "TSK_torque_skinning: refusing to write node" "$w/$cmd.log" || fail "$sample $cmd: no refusal message: $(tail -5 "$w/$cmd.log")"
      grep -q "torqueskin reattach" "$w/$cmd.log" || fail "$sample $cmd: the refusal does not say what to do"
      grep -q "^ *- " "$w/$cmd.log" || fail "$sample $cmd: the refusal does not name what changed"
      printf '%-8s refused %5.1f s  %s\n' "$cmd" "$secs" "$(grep -m1 '^ *- ' "$w/$cmd.log" | sed 's/^ *- //')"
    fi
  done

  # Without the config: the CLI does not know the extension and drops it (what users get without it).
  "$GT" copy "$w/fitted.glb" "$w/noconfig.glb" >"$w/noconfig.log" 2>&1 || fail "$sample: copy without the config failed"
  grep -q 'Missing optional extension, "TSK_torque_skinning"' "$w/noconfig.log" || fail "$sample: no 'Missing optional extension' warning without the config"
  if grep -q TSK_torque_skinning <(head -c 200000 "$w/noconfig.glb" | tr -d '\0'); then
    fail "$sample: the extension survived without the config (then the plugin is not needed: update README)"
  else
    echo "without --config: TSK_torque_skinning dropped (as documented)"
  fi

  if [ $tracks = 1 ]; then
    # Pointers the plugin cannot carry (the first pointer channel of the input, re-aimed).
    carrier=$(python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); from tsk_gltf import Asset, tsk_extensions; print(tsk_extensions(Asset(sys.argv[2]).json)[0][0])' "$HERE" "$w/fitted.glb")
    for bad in "/nodes/$carrier/extensions/TSK_torque_skinning/torques/7/value" "/nodes/$((carrier + 1))/extensions/TSK_torque_skinning/torque/value" "/materials/0/alphaCutoff"; do
      python3 - "$HERE" "$w/fitted.glb" "$w/bad_pointer.glb" "$bad" <<'PY' || { fail "$sample: making the bad-pointer asset"; continue; }
import json, os, struct, sys
sys.path.insert(0, sys.argv[1])
from tsk_gltf import CHUNK_BIN, CHUNK_JSON, GLB_MAGIC, read_container
gltf, blob, _ = read_container(sys.argv[2])
ch = next(c for a in gltf["animations"] for c in a["channels"] if c["target"]["path"] == "pointer")
ch["target"]["extensions"]["KHR_animation_pointer"]["pointer"] = sys.argv[4]
js = json.dumps(gltf).encode()
js += b" " * ((4 - len(js) % 4) % 4)
with open(sys.argv[3], "wb") as f:
    f.write(struct.pack("<III", GLB_MAGIC, 2, 28 + len(js) + len(blob)) + struct.pack("<II", len(js), CHUNK_JSON) + js)
    f.write(struct.pack("<II", len(blob), CHUNK_BIN) + blob)
PY
      rm -f "$w/bad_out.glb"
      "$GT" copy "$w/bad_pointer.glb" "$w/bad_out.glb" --config "$CONFIG" >"$w/bad.log" 2>&1
      rc=$?
      if [[ $bad == /nodes/* ]]; then
        [ $rc -ne 0 ] || fail "$sample: a pointer to a missing torque channel ($bad) was accepted"
        [ -e "$w/bad_out.glb" ] && fail "$sample: a refused pointer ($bad) left an output"
        grep -qF "\"$bad\"" "$w/bad.log" || fail "$sample: the error for $bad does not name the pointer: $(tail -3 "$w/bad.log")"
        echo "pointer $bad: refused: $(grep -m1 'TSK_torque_skinning: animation' "$w/bad.log" | sed 's/.*\/pointer "[^"]*"): //' | cut -c1-160)"
      else
        [ $rc -eq 0 ] || { fail "$sample: copy with a pointer to another property failed: $(tail -3 "$w/bad.log")"; continue; }
        grep -q "the channel is removed" "$w/bad.log" || fail "$sample: no warning that the $bad channel is removed"
        node "$HERE/run_gltf_validator.mjs" --modules "$NPMDIR" "$w/bad_out.glb" >"$w/bad.validator" 2>&1 ||
          fail "$sample: glTF-Validator on the output without the $bad channel: $(grep -E 'ERROR|WARNING' "$w/bad.validator" | head -3)"
        grep -qF "$bad" <(head -c 200000 "$w/bad_out.glb" | tr -d '\0') && fail "$sample: the $bad channel survived (written without its pointer?)"
        echo "pointer $bad: channel removed with a warning, output valid"
      fi
    done
    continue # the stale-asset cases below are the limb samples'
  fi

  # Stale assets: the extension kept, the mesh changed. torqueskin must refuse every one.
  mkdir -p "$w/stale"
  GLTF_TRANSFORM_CLI="$NPMDIR/node_modules/@gltf-transform/cli" node "$HERE/gltf_transform_make_stale.mjs" "$PLUGIN" "$w/fitted.glb" "$w/stale" >"$w/stale.txt" 2>"$w/stale.log" ||
    { fail "$sample: making stale assets: $(tail -5 "$w/stale.log")"; continue; }
  while read -r _ name what; do
    f="$w/stale/stale_$name.glb"
    python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); from tsk_gltf import Asset, tsk_extensions; sys.exit(0 if tsk_extensions(Asset(sys.argv[2]).json) else 1)' "$HERE" "$f" ||
      { fail "$sample stale $name: the extension did not survive (the test-only bypass failed)"; continue; }
    for run in "pose cpu" "pose vulkan" "pose gl" "bench"; do
      set -- $run
      if [ "$1" = bench ]; then
        "$TSK" bench "$f" --frames 2 >"$w/stale/$name.out" 2>"$w/stale/$name.err"
      else
        "$TSK" -q pose "$f" --pose "$pose" --torque "$torque" -o "$w/stale/posed_$name.glb" --backend "$2" >"$w/stale/$name.out" 2>"$w/stale/$name.err"
      fi
      rc=$?
      if [ $rc -eq 0 ]; then
        fail "$sample stale $name ($what): torqueskin $run accepted it"
      elif ! grep -qE 'TSK_[A-Z_]+|built without the GLSL runtime' "$w/stale/$name.err"; then
        fail "$sample stale $name: torqueskin $run exit $rc without a clear error: $(head -c 300 "$w/stale/$name.err")"
      fi
    done
    printf 'stale %-9s refused by pose (cpu, vulkan, gl) and bench: %s\n' "$name" "$(grep -oE '\(TSK_[A-Z_]+' "$w/stale/$name.err" | head -1 | tr -d '(')"
  done < <(grep '^case ' "$w/stale.txt")
  [ "$(grep -c '^case ' "$w/stale.txt")" -eq 6 ] || fail "$sample: expected 6 stale cases, got $(grep -c '^case ' "$w/stale.txt")"
done

echo
if [ "$FAILURES" -gt 0 ]; then
  echo "gltf_transform_pipeline: $FAILURES check(s) failed"
  exit 1
fi
echo "gltf_transform_pipeline: all checks passed"
