#!/usr/bin/env bash
# Hostile glTF files against every command that loads glTF: make_hostile_corpus.py damages one small
# valid fitted arm per class (deep JSON, sizes past the bytes present, FIFO/directory URIs, URIs that
# leave the folder). `inspect`, `pose` (as --pose and as MODEL) and `fit` (as the rig and as an example)
# must exit 1 with a message naming the file (and the JSON pointer where there is one), within 20 s,
# without writing an output; `lint` must not crash or hang. Then --allow-external-uris lets the ../
# escape load when the file it names is a valid buffer.
# Usage: hostile_inputs.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
tiny_arm "$scratch/valid.glb"
make_corpus make_hostile_corpus.py

# shellcheck source=manifest_with.sh
source "$src/tests/cli/manifest_with.sh"

# run NAME EXPECT OUTFILE COMMAND...: exit 1, names the file and EXPECT, no OUTFILE.
run() {
  local name=$1 expect=$2 outfile=$3
  shift 3
  rm -f "$outfile"
  local out rc
  out=$(timeout 20 "$@" 2>&1)
  rc=$?
  local what="$name: ${*:2}"
  if [ "$rc" -ge 124 ]; then
    fail "$what: crashed or hung (exit $rc)"
    echo "$out" | tail -3 >&2
    return
  fi
  [ "$rc" = 1 ] || { fail "$what: exit $rc, expected 1"; echo "$out" | tail -3 >&2; }
  grep -qF "$name" <<< "$out" || { fail "$what: the message does not name the file"; echo "$out" | tail -3 >&2; }
  [ -z "$expect" ] || grep -qF -- "$expect" <<< "$out" || { fail "$what: the message lacks '$expect'"; echo "$out" | tail -3 >&2; }
  [ ! -e "$outfile" ] || fail "$what: wrote $outfile"
}

while IFS='|' read -r name expect; do
  [ -z "$name" ] && continue
  file="$scratch/corpus/in/$name"
  o="$scratch/out_$name.glb"
  run "$name" "$expect" "$o" "$bin" inspect "$file"
  run "$name" "$expect" "$o" "$bin" pose "$scratch/valid.glb" --pose "$file" --torque 10 -o "$o"
  run "$name" "$expect" "$o" "$bin" pose "$file" --pose "$scratch/valid.glb" --torque 10 -o "$o"
  manifest_with rig "$file" "$scratch/m_rig.json"
  run "$name" "$expect" "$o" "$bin" -q fit "$scratch/m_rig.json" -o "$o"
  manifest_with example "$file" "$scratch/m_example.json"
  run "$name" "$expect" "$o" "$bin" -q fit "$scratch/m_example.json" -o "$o"
  timeout 20 "$bin" lint "$file" > /dev/null 2>&1
  rc=$?
  [ "$rc" -lt 124 ] || fail "$name: lint crashed or hung (exit $rc)"
  checked=$((checked + 1))
done < "$scratch/cases.txt"
[ "$checked" -ge 16 ] || fail "only $checked hostile cases (16 wanted)"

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

echo "hostile inputs: $checked cases"
exit $status
