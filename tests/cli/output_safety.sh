#!/usr/bin/env bash
# Lost or corrupted files (issue 13): every command that writes (fit, pose, lint -o, eval --csv /
# --report, synth, preview) refuses an output that is one of its inputs — the manifest, the rig, an
# example, an external buffer or image, the pose file, the model — reached by the same path, a symbolic
# link, a hard link or a `..` path, and the .bin a .gltf output would write beside it; it exits 2
# naming the output and leaves the input byte for byte as it was. Then: synth refuses a non-empty
# folder unless --force; devices are written in place with their errors reported (/dev/full), never
# renamed over; a write error on a regular file (RLIMIT_FSIZE stands in for a full disk) exits 2
# naming the output, keeps the old file and leaves no temporary; a .gltf + .bin output replaced is a
# complete new pair. make_output_cases.py builds the inputs.
# Usage: output_safety.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
cd "$scratch" || exit 1
# lbs-relative: the default `auto` formulation is not the subject here.
tiny_arm model.glb --formulation lbs-relative
first=$(python3 "$src/tests/cli/make_output_cases.py" arm cases) || { echo "FAIL: make_output_cases.py" >&2; exit 1; }
pose=arm/heldout/000.glb
ln -s ../model.glb cases/model_symlink.glb
ln model.glb cases/model_hardlink.glb

# Checksums of every input, compared at the end.
inputs=(model.glb "$pose" arm/manifest.json arm/rig.glb "$first" cases/rig_gltf/rig.gltf cases/rig_gltf/data.bin cases/rig_gltf/skin.png
  cases/gltf_manifest.json)
sha256sum "${inputs[@]}" > sums.txt

# refused NAME OUTPUT COMMAND...: exit 2, the message names OUTPUT and says it is an input.
refused() {
  local name=$1 output=$2
  shift 2
  local out rc
  out=$(timeout 60 "$@" 2>&1)
  rc=$?
  [ "$rc" = 2 ] || { fail "$name: exit $rc, expected 2 ($*)"; echo "$out" | tail -3 >&2; return; }
  grep -qF -- "$output" <<< "$out" || { fail "$name: the message does not name $output"; echo "$out" | tail -3 >&2; }
  grep -qiF "input" <<< "$out" || { fail "$name: the message does not say $output is an input"; echo "$out" | tail -3 >&2; }
}

fitq=("$bin" -q fit --formulation lbs-relative)
evalq=("$bin" -q eval --formulation lbs-relative)
poseq=("$bin" -q pose)

# fit: the rig, an example (by every alias), the rig's external buffer (as the sidecar of a .gltf).
refused fit-rig arm/rig.glb "${fitq[@]}" arm/manifest.json -o arm/rig.glb
refused fit-example "$first" "${fitq[@]}" arm/manifest.json -o "$first"
refused fit-example-symlink cases/example_symlink.glb "${fitq[@]}" arm/manifest.json -o cases/example_symlink.glb
refused fit-example-hardlink cases/example_hardlink.glb "${fitq[@]}" arm/manifest.json -o cases/example_hardlink.glb
refused fit-example-dotdot arm/../arm/examples/../rig.glb "${fitq[@]}" arm/manifest.json -o arm/../arm/examples/../rig.glb
refused fit-gltf-rig cases/rig_gltf/rig.gltf "${fitq[@]}" cases/gltf_manifest.json -o cases/rig_gltf/rig.gltf
refused fit-rig-buffer-sidecar cases/rig_gltf/data.gltf "${fitq[@]}" cases/gltf_manifest.json -o cases/rig_gltf/data.gltf
[ ! -e cases/rig_gltf/data.gltf ] || fail "fit-rig-buffer-sidecar wrote cases/rig_gltf/data.gltf"

# pose: the model (every alias), the pose file, the pose file's buffer.
refused pose-model model.glb "${poseq[@]}" model.glb --pose "$pose" --torque 5 -o model.glb
refused pose-model-symlink cases/model_symlink.glb "${poseq[@]}" model.glb --pose "$pose" --torque 5 -o cases/model_symlink.glb
refused pose-model-hardlink cases/model_hardlink.glb "${poseq[@]}" model.glb --pose "$pose" --torque 5 -o cases/model_hardlink.glb
refused pose-model-dotdot arm/../model.glb "${poseq[@]}" model.glb --pose "$pose" --torque 5 -o arm/../model.glb
refused pose-posefile "$pose" "${poseq[@]}" model.glb --pose "$pose" --torque 5 -o "$pose"
refused pose-posefile-gltf cases/rig_gltf/rig.gltf "${poseq[@]}" model.glb --pose cases/rig_gltf/rig.gltf --torque 5 -o cases/rig_gltf/rig.gltf
refused pose-posefile-buffer cases/rig_gltf/data.gltf "${poseq[@]}" model.glb --pose cases/rig_gltf/rig.gltf --torque 5 -o cases/rig_gltf/data.gltf

# lint -o: the linted file, its buffer, its image.
refused lint-self model.glb "$bin" lint model.glb -o model.glb
refused lint-hardlink cases/model_hardlink.glb "$bin" lint model.glb -o cases/model_hardlink.glb
refused lint-buffer cases/rig_gltf/data.bin "$bin" lint cases/rig_gltf/rig.gltf -o cases/rig_gltf/data.bin
refused lint-image cases/rig_gltf/skin.png "$bin" lint cases/rig_gltf/rig.gltf -o cases/rig_gltf/skin.png

# eval --csv: the manifest, the rig, an example, the rig's external buffer and image.
refused eval-csv-manifest arm/manifest.json "${evalq[@]}" arm/manifest.json --csv arm/manifest.json
refused eval-csv-rig arm/rig.glb "${evalq[@]}" arm/manifest.json --csv arm/rig.glb
refused eval-csv-example cases/example_symlink.glb "${evalq[@]}" arm/manifest.json --csv cases/example_symlink.glb
refused eval-csv-buffer cases/rig_gltf/data.bin "${evalq[@]}" cases/gltf_manifest.json --csv cases/rig_gltf/data.bin
refused eval-csv-image cases/rig_gltf/skin.png "${evalq[@]}" cases/gltf_manifest.json --csv cases/rig_gltf/skin.png

# preview -o: the model and the pose file (when torqueskin-preview is built).
if [ "$have_preview" = 1 ]; then
  refused preview-model model.glb "$bin" preview model.glb -o model.glb
  refused preview-symlink cases/model_symlink.glb "$bin" preview model.glb -o cases/model_symlink.glb
  refused preview-pose "$pose" "$bin" preview model.glb --pose "$pose" -o "$pose"
fi

# synth: a non-empty folder is refused unless --force (a --from rig's own folder too).
out=$("$bin" -q synth arm --rings 8 --segments 8 -o arm 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF -- "--force" <<< "$out" && grep -qF "arm" <<< "$out" || fail "synth into a non-empty folder: exit $rc: $out"
out=$("$bin" -q synth --from arm/rig.glb -o arm 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF -- "--force" <<< "$out" || fail "synth --from RIG -o RIG's folder: exit $rc: $out"
touch notafolder
out=$("$bin" -q synth arm -o notafolder 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF "notafolder" <<< "$out" || fail "synth -o FILE: exit $rc: $out"
mkdir forced && touch forced/keep.txt
"$bin" -q synth arm --rings 8 --segments 8 -o forced --force > /dev/null || fail "synth --force into a non-empty folder failed"
[ -f forced/manifest.json ] && [ -f forced/keep.txt ] || fail "synth --force did not write the sample beside the folder's files"

sha256sum --quiet -c sums.txt || fail "an input changed"

# Devices: written in place, errors reported, never renamed over. A private "full" device node (as
# root) so that a broken build replaces only this copy, never the machine's /dev/full.
full=/dev/full
if mknod full_device c 1 7 2> /dev/null; then full="$scratch/full_device"; fi
[ -c "$full" ] || { echo "FAIL: no full device to test with" >&2; exit 1; }
out=$("$bin" lint model.glb -o "$full" 2>&1 > /dev/null); rc=$?
[ "$rc" = 2 ] && grep -qF "$full" <<< "$out" || fail "lint -o $full: exit $rc: $out"
[ -c "$full" ] || fail "lint -o $full replaced the device node"
[ -c "$full" ] || mknod -m 666 "$full" c 1 7 2> /dev/null
out=$("${evalq[@]}" arm/manifest.json --csv "$full" 2>&1 > /dev/null); rc=$?
[ "$rc" = 2 ] && grep -qF "$full" <<< "$out" || fail "eval --csv $full: exit $rc: $out"
[ -c "$full" ] || fail "eval --csv $full replaced the device node"
# -o /dev/stdout, through a private link like /dev/stdout's (a broken build replaces only the link):
# into a pipe it is written in place; into a redirected regular file it replaces that file.
ln -s /proc/self/fd/1 my_stdout
"$bin" lint model.glb -o my_stdout 2> /dev/null | cat > stdout_report.txt || fail "lint -o /dev/stdout into a pipe failed"
grep -q '"mimeType"' stdout_report.txt || fail "lint -o /dev/stdout into a pipe wrote no report"
[ -L my_stdout ] || fail "lint -o /dev/stdout replaced the link"

# A write error on a regular file: exit 2 naming it, the old file kept, no temporary left.
limited() { (ulimit -f 1; trap '' XFSZ; exec "$@"); }  # 512 bytes: every output below is larger
mkdir full && echo old > full/a.glb && echo old > full/a.csv && echo old > full/a.json
out=$(limited "${fitq[@]}" arm/manifest.json -o full/a.glb 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF "full/a.glb" <<< "$out" || fail "fit on a full disk: exit $rc: $out"
out=$(limited "$bin" -q pose model.glb --pose "$pose" --torque 5 -o full/a.glb 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF "full/a.glb" <<< "$out" || fail "pose on a full disk: exit $rc: $out"
out=$(limited "$bin" -q pose model.glb --pose "$pose" --torque 5 -o full/b.gltf 2>&1); rc=$?
[ "$rc" = 2 ] && grep -qF "full/b" <<< "$out" || fail "pose .gltf on a full disk: exit $rc: $out"
out=$(limited "${evalq[@]}" arm/manifest.json --csv full/a.csv 2>&1 > /dev/null); rc=$?
[ "$rc" = 2 ] && grep -qF "full/a.csv" <<< "$out" || fail "eval --csv on a full disk: exit $rc: $out"
out=$(limited "$bin" lint model.glb arm/rig.glb "$pose" --format json -o full/a.json 2>&1 > /dev/null); rc=$?
[ "$rc" = 2 ] && grep -qF "full/a.json" <<< "$out" || fail "lint -o on a full disk: exit $rc: $out"
for f in a.glb a.csv a.json; do [ "$(cat full/$f)" = old ] || fail "a failed write changed full/$f"; done
[ "$(ls full | sort | tr '\n' ' ')" = "a.csv a.glb a.json " ] || fail "a failed write left files behind: $(ls full)"

# A .gltf + .bin output replaced: a complete new pair, the old buffer gone once it is unused.
"${poseq[@]}" model.glb --pose "$pose" --torque 5 -o pair.gltf || fail "pose -o pair.gltf"
"${poseq[@]}" model.glb --pose "$pose" --torque 30 -o pair.gltf || fail "pose -o pair.gltf (again)"
bin2=$(python3 -c 'import json,sys; print(json.load(open("pair.gltf"))["buffers"][0]["uri"])')
[ "$bin2" != pair.bin ] || fail "the new .bin was written over the one the old .gltf names"
[ -f "$bin2" ] && [ ! -e pair.bin ] || fail "after replacing the pair: $(ls pair*)"
"$bin" -q inspect pair.gltf > /dev/null || fail "the replaced pair does not load"

leftovers=$(find . -name '*.tmp.*')
[ -z "$leftovers" ] || fail "temporary files left behind: $leftovers"
[ "$status" = 0 ] && echo "output safety: ok"
exit "$status"
