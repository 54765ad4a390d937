#!/usr/bin/env bash
# The shipped samples are exactly what `torqueskin synth` writes: regenerate arm and leg into the
# scratch folder and compare every file (heldout_parent* included), byte for byte, in both directions (nothing missing, nothing extra).
# Usage: synth_reproducible.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -euo pipefail

bin="$1"
src="$2"
scratch="$3"

status=0
for limb in arm leg; do
  shipped="$src/samples/$limb"
  fresh="$scratch/$limb"
  if [ ! -d "$shipped" ]; then
    echo "FAIL: $shipped is missing" >&2
    exit 1
  fi
  rm -rf "$fresh"
  mkdir -p "$scratch"
  "$bin" --quiet synth "$limb" -o "$fresh"

  # The parent-joint held-out set (samples/README.md): its manifests and files are compared like the rest.
  for f in heldout_parent.json heldout_parent_30.json heldout_parent_60.json heldout_parent/000.glb; do
    [ -f "$fresh/$f" ] || { echo "FAIL: $limb: synth wrote no $f" >&2; status=1; }
  done
  shipped_list="$(cd "$shipped" && find . -type f | LC_ALL=C sort)"
  fresh_list="$(cd "$fresh" && find . -type f | LC_ALL=C sort)"
  if [ "$shipped_list" != "$fresh_list" ]; then
    echo "FAIL: $limb: the regenerated files differ from samples/$limb:" >&2
    diff <(echo "$shipped_list") <(echo "$fresh_list") >&2 || true
    status=1
    continue
  fi
  count=0
  while IFS= read -r f; do
    if ! cmp -s "$shipped/$f" "$fresh/$f"; then
      echo "FAIL: $limb: $f differs from the shipped sample (regenerate with: torqueskin synth $limb -o samples/$limb --force)" >&2
      status=1
    fi
    count=$((count + 1))
  done <<< "$shipped_list"
  echo "$limb: $count files compared"
done
exit $status
