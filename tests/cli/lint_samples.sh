#!/usr/bin/env bash
# Every valid output of `torqueskin fit` on the shipped samples lints with 0 errors and 0 warnings:
# arm and leg (samples/<limb>, or freshly synthesised when the repository has none yet), all three
# formulations (lbs-relative, paper, rest), as .glb and as .gltf + .bin, and Draco-compressed (fit --draco).
# Usage: lint_samples.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

bin="$1"
src="$2"
scratch="$3"
rm -rf "$scratch"
mkdir -p "$scratch"

status=0
for limb in arm leg; do
  if [ -f "$src/samples/$limb/manifest.json" ]; then
    manifest="$src/samples/$limb/manifest.json"
  else
    "$bin" --quiet synth "$limb" -o "$scratch/$limb" || { echo "FAIL: synth $limb" >&2; status=1; continue; }
    manifest="$scratch/$limb/manifest.json"
  fi
  for variant in lbs-relative.glb lbs-relative.gltf paper.glb paper.gltf rest.glb rest.gltf draco.glb; do
    case "$variant" in
      draco.*) options=(--draco) ;;
      *) options=(--formulation "${variant%.*}") ;;
    esac
    out="$scratch/${limb}_${variant}"
    if ! "$bin" --quiet fit "${options[@]}" "$manifest" -o "$out"; then
      echo "FAIL: fit $limb ${options[*]}" >&2
      status=1
      continue
    fi
    report=$("$bin" lint --fail-on warning "$out")
    rc=$?
    echo "$report" | tail -1
    if [ "$rc" != 0 ] || ! grep -q ": passed: 0 errors, 0 warnings" <<< "$report"; then
      echo "FAIL: $out does not lint clean (exit $rc):" >&2
      echo "$report" >&2
      status=1
    fi
  done
done
exit $status
