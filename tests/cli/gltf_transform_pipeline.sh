#!/usr/bin/env bash
# CTest cli_gltf_transform_pipeline: fitted assets through the real glTF-Transform CLI
# (@gltf-transform/cli, pinned below) with the TSK_torque_skinning plugin (tools/gltf-transform/).
#
#   gltf_transform_pipeline.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# For both limb samples (fitted here) and each command of COMMANDS, run with
# --config tools/gltf-transform/gltf-transform.config.mjs:
#   - the commands the plugin keeps the model through exit 0, and their output is lint clean
#     (`torqueskin lint --fail-on warning`), conforms (check_tsk_conformance.py), has no glTF-Validator
#     error or warning, and poses (one example pose of the sample at its mid torque) within 1e-6 of the
#     bounding-box diagonal of the fitted input's posed result;
#   - the commands that would make the model stale exit non-zero, write no output, and say what changed
#     and what to do (`torqueskin reattach`).
# Without the config the extension is dropped (glTF-Transform warns "Missing optional extension").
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

for sample in arm leg; do
  w="$WORK/$sample"
  mkdir -p "$w"
  echo
  echo "== $sample"
  "$TSK" -q fit "$SRC/samples/$sample/manifest.json" -o "$w/fitted.glb" || { fail "$sample: fit"; continue; }
  # One example pose at the mid torque of the trained range.
  read -r pose torque < <(python3 - "$SRC/samples/$sample/manifest.json" <<'PY'
import json, os, sys
m = json.load(open(sys.argv[1]))
mid = (m["torque"]["min"] + m["torque"]["max"]) / 2
e = min(m["examples"], key=lambda e: abs(e["torque"] - mid))
print(os.path.join(os.path.dirname(sys.argv[1]), e["file"]), e["torque"])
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
      python3 "$HERE/check_tsk_conformance.py" "$out" >"$w/$cmd.conf" 2>&1 || fail "$sample $cmd: conformance: $(tail -3 "$w/$cmd.conf")"
      node "$HERE/run_gltf_validator.mjs" --modules "$NPMDIR" "$out" >"$w/$cmd.validator" 2>&1 ||
        fail "$sample $cmd: glTF-Validator: $(grep -E 'ERROR|WARNING' "$w/$cmd.validator" | head -3)"
      if "$TSK" -q pose "$out" --pose "$pose" --torque "$torque" -o "$w/posed_$cmd.glb" 2>"$w/$cmd.pose"; then
        dev=$(python3 "$HERE/gltf_transform_compare.py" "$w/fitted.glb" "$w/posed_fitted.glb" "$out" "$w/posed_$cmd.glb") ||
          fail "$sample $cmd: posed result differs: $dev"
      else
        fail "$sample $cmd: pose: $(cat "$w/$cmd.pose")"
        dev="-"
      fi
      printf '%-8s kept    %5.1f s  %8d -> %8d bytes  %s\n' "$cmd" "$secs" "$in_bytes" "$(stat -c %s "$out")" "$dev"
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
