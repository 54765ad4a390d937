#!/usr/bin/env bash
# Hostile glTF files against every command that loads glTF: make_hostile_corpus.py damages one small
# valid fitted arm per class (deep JSON, sizes past the bytes present, FIFO/directory URIs, URIs that
# leave the folder). Every command that takes a glTF gets each case in every place it takes one: as a
# fitted model (inspect, pose, bench, preview), as a pose (pose --pose, preview --pose), as the rig and
# as an example of a manifest (fit, eval) and as synth --from's rig; each must exit 1 with a message
# naming the file (and the JSON pointer where there is one) and no library text, within 20 s, without
# writing an output. `lint` must refuse it too (its codes: lint_corpus.sh). Then --allow-external-uris
# lets the ../ escape load when the file it names is a valid buffer.
# Usage: hostile_inputs.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
tiny_arm "$scratch/valid.glb"
make_corpus make_hostile_corpus.py

# shellcheck source=manifest_with.sh
source "$src/tests/cli/manifest_with.sh"

# run NAME EXPECT OUTFILE COMMAND...: exit 1, names the file and EXPECT, no library text, no OUTFILE
# (a file or a folder), within 20 s.
runs=0
run() {
  local name=$1 expect=$2 outfile=$3
  shift 3
  rm -rf "$outfile"
  local out rc
  out=$(timeout 20 "$@" 2>&1 < /dev/null)
  rc=$?
  runs=$((runs + 1))
  local what="$name: ${*:2}"
  if [ "$rc" -ge 124 ]; then
    fail "$what: crashed or hung (exit $rc)"
    echo "$out" | tail -3 >&2
    return
  fi
  [ "$rc" = 1 ] || { fail "$what: exit $rc, expected 1"; echo "$out" | tail -3 >&2; }
  grep -qF "$name" <<< "$out" || { fail "$what: the message does not name the file"; echo "$out" | tail -3 >&2; }
  [ -z "$expect" ] || grep -qF -- "$expect" <<< "$out" || { fail "$what: the message lacks '$expect'"; echo "$out" | tail -3 >&2; }
  ! grep -qE "$library_text" <<< "$out" || { fail "$what: library text in the message"; echo "$out" | tail -3 >&2; }
  [ ! -e "$outfile" ] || fail "$what: wrote $outfile"
}

# Every case is a damaged fitted arm, so it can stand in every place a command takes a glTF.
while IFS='|' read -r name expect; do
  [ -z "$name" ] && continue
  file="$scratch/corpus/in/$name"
  o="$scratch/out_$name.glb"
  # As a fitted model.
  run "$name" "$expect" "$o" "$bin" inspect "$file"
  run "$name" "$expect" "$o" "$bin" pose "$file" --pose "$scratch/valid.glb" --torque 10 -o "$o"
  run "$name" "$expect" "$o" "$bin" bench "$file" --frames 2 --repetitions 1
  [ "$have_preview" = 0 ] || run "$name" "$expect" "$o.png" "$bin" preview "$file" -o "$o.png"
  # As a pose.
  run "$name" "$expect" "$o" "$bin" pose "$scratch/valid.glb" --pose "$file" --torque 10 -o "$o"
  [ "$have_preview" = 0 ] || run "$name" "$expect" "$o.png" "$bin" preview "$scratch/valid.glb" --pose "$file" -o "$o.png"
  # As a rig and as an example of a manifest (fit, eval), and as synth's rig.
  for role in rig example; do
    manifest_with "$role" "$file" "$scratch/m_$role.json"
    run "$name" "$expect" "$o" "$bin" -q fit "$scratch/m_$role.json" -o "$o"
    run "$name" "$expect" "$o" "$bin" -q eval "$scratch/m_$role.json" --fr-degree 1 --fs-degree 1
  done
  run "$name" "$expect" "$scratch/synth_out" "$bin" -q synth --from "$file" -o "$scratch/synth_out"
  # lint reports in its own codes (lint_corpus.sh checks which): here it refuses, naming the file.
  run "$name" "" "$o" "$bin" lint "$file"
  checked=$((checked + 1))
done < "$scratch/cases.txt"
[ "$checked" -ge 16 ] || fail "only $checked hostile cases (16 wanted)"
# 10 commands per case, and the 2 preview ones where torqueskin-preview is built.
wanted=$((checked * (10 + 2 * have_preview)))
[ "$runs" = "$wanted" ] || fail "$runs runs ($wanted wanted)"

# The input path itself a FIFO or a directory: an error naming it (1 or 2), never a blocking open.
for p in "$scratch/corpus/in/fifo.bin" "$scratch/corpus/in/folder.bin"; do
  for cmd in inspect lint; do
    out=$(timeout 20 "$bin" $cmd "$p" 2>&1); rc=$?
    { [ "$rc" = 1 ] || [ "$rc" = 2 ]; } || fail "$cmd $p: exit $rc, expected 1 or 2"
    grep -qF "$(basename "$p")" <<< "$out" || fail "$cmd $p: the message does not name it"
  done
  out=$(timeout 20 "$bin" pose "$scratch/valid.glb" --pose "$p" --torque 10 -o "$scratch/p.glb" 2>&1); rc=$?
  { [ "$rc" = 1 ] || [ "$rc" = 2 ]; } || fail "pose --pose $p: exit $rc, expected 1 or 2"
  [ ! -e "$scratch/p.glb" ] || fail "pose --pose $p wrote an output"
done

# The opt-out: with --allow-external-uris the ../ escape names a valid buffer and loads.
esc="$scratch/corpus/in/dotdot_uri.gltf"
timeout 20 "$bin" --allow-external-uris inspect "$esc" > "$scratch/allowed.txt" 2>&1 || { fail "--allow-external-uris inspect of the ../ escape failed"; tail -3 "$scratch/allowed.txt" >&2; }
timeout 20 "$bin" inspect --allow-external-uris "$esc" > /dev/null 2>&1 || fail "--allow-external-uris after the command is not accepted"
timeout 20 "$bin" --allow-external-uris pose "$esc" --pose "$scratch/valid.glb" --torque 10 -o "$scratch/allowed_pose.glb" > /dev/null 2>&1 ||
  fail "--allow-external-uris pose of the ../ escape failed"
# ... and the other checks still apply with it.
out=$(timeout 20 "$bin" --allow-external-uris inspect "$scratch/corpus/in/fifo_uri.gltf" 2>&1); rc=$?
[ "$rc" = 1 ] && grep -qF FIFO <<< "$out" || fail "--allow-external-uris must not open a FIFO (exit $rc)"

echo "hostile inputs: $checked cases, $runs runs"
exit $status
