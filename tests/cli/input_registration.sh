#!/usr/bin/env bash
# Every file a command reads is registered as an input and opened only as a regular file (issue 13):
# - synth makehuman registers the files it reads under --data: an -o that would write over one of
#   them (the same folder, or a link in the output folder) exits 2 before writing anything;
# - eval --report checks the images torqueskin-preview will write against eval's inputs and against
#   each other (and the CSV) before the study: exit 2 naming both, the input left as it was;
# - stats reads its CSV through the regular-file reader: a folder, a device or a FIFO exits 2 naming
#   the file, never blocking;
# - preview --error-against refuses an example whose primitives are split differently from the
#   model's, with fit's message (exit 1, no image).
# (The morph-weight rule and the finiteness of eval's outputs are unit tests: morph_weights_test,
# eval_test EvalCsv.*, output_safety_test OutputsOfOneCommandAreDistinct.)
# Usage: input_registration.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "$2/tests/cli/cli_test_common.sh"
cd "$scratch" || exit 1

# expect RC WHAT COMMAND...: exits RC within 60 s and the message contains WHAT.
expect() {
  local rc=$1 what=$2
  shift 2
  local out got
  out=$(timeout 60 "$@" 2>&1)
  got=$?
  [ "$got" = "$rc" ] || { fail "${*:2}: exit $got, expected $rc"; echo "$out" | tail -3 >&2; }
  grep -qF -- "$what" <<< "$out" || { fail "${*:2}: the message lacks '$what'"; echo "$out" | tail -3 >&2; }
}

"$bin" -q synth arm --rings 8 --segments 8 -o arm > /dev/null || { echo "FAIL: synth arm" >&2; exit 1; }
"$bin" -q fit arm/manifest.json --formulation lbs-relative -o model.glb || { echo "FAIL: fit" >&2; exit 1; }
cp arm/manifest.json manifest.orig

# --- synth makehuman: the files read under --data are inputs.
data="$src/../shared/data/MakeHuman_MPFB2"
if [ -d "$data" ]; then
  cp -r "$data" mh_data
  cp mh_data/3dobjs/base.obj base.orig
  # -o is --data itself: LICENSE.md would be copied over itself, and nothing may be written first.
  expect 2 "mh_data/LICENSE.md: is an input" "$bin" -q synth makehuman --data mh_data -o mh_data --force
  [ ! -e mh_data/rig.glb ] && [ ! -e mh_data/manifest.json ] || fail "synth makehuman -o DATA wrote into the data folder"
  # A link in the output folder to a file read under --data.
  mkdir mh_out
  ln -s ../mh_data/3dobjs/base.obj mh_out/rig.glb
  expect 2 "mh_out/rig.glb: is the input" "$bin" -q synth makehuman --data mh_data -o mh_out --force
  cmp -s base.orig mh_data/3dobjs/base.obj || fail "synth makehuman replaced --data's base.obj through a link"
  [ ! -e mh_out/manifest.json ] || fail "synth makehuman wrote a sample before refusing"
else
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$data not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "NOTE: $data not found: synth makehuman not checked"
fi

# --- eval --report: the images are checked against the inputs and against each other.
eval_args=(-q eval arm/manifest.json --formulation lbs-relative --fr-degree 1 --fs-degree 1)
mkdir rep_input
ln -s ../arm/manifest.json rep_input/errors_best.png
expect 2 "rep_input/errors_best.png: is the input arm/manifest.json" "$bin" "${eval_args[@]}" --report rep_input
cmp -s manifest.orig arm/manifest.json || fail "eval --report replaced the manifest through an image link"
[ ! -e rep_input/report.md ] || fail "eval --report wrote report.md before refusing"
mkdir rep_same
: > rep_same/blend.png
ln -s blend.png rep_same/errors_worst.png
expect 2 "is the same file as rep_same/errors_worst.png" "$bin" "${eval_args[@]}" --report rep_same
[ ! -e rep_same/report.md ] || fail "eval --report wrote report.md with two images on one file"
mkdir rep_csv
expect 2 "rep_csv/report.md: is the same file as rep_csv/report.md" "$bin" "${eval_args[@]}" --report rep_csv --csv rep_csv/report.md
# The valid report is still written, with its images where torqueskin-preview is built.
expect 0 "" "$bin" "${eval_args[@]}" --report rep_ok --csv errors.csv
[ -s rep_ok/report.md ] || fail "eval --report wrote no report.md"
[ "$have_preview" = 0 ] || [ -s rep_ok/errors_best.png ] || fail "eval --report drew no heat map"

# --- stats: only regular files, never blocking.
mkfifo fifo.csv
mkdir folder.csv
expect 2 "fifo.csv: is a FIFO, not a regular file" "$bin" stats fifo.csv
expect 2 "folder.csv" "$bin" stats folder.csv
expect 2 "/dev/null: is a device, not a regular file" "$bin" stats /dev/null
expect 2 "nope.csv" "$bin" stats nope.csv
expect 0 "" "$bin" stats errors.csv

# --- preview --error-against: the example's primitives split as the model's (fit's check).
python3 "$src/tests/cli/make_silent_wrong_corpus.py" model.glb corpus > /dev/null || fail "make_silent_wrong_corpus.py"
if [ "$have_preview" = 1 ] && [ -f corpus/primitives_split.glb ]; then
  expect 1 "primitives split at other vertices than the rig's" "$bin" preview model.glb --error-against corpus/primitives_split.glb \
    --torques 10 -o split.png
  [ ! -e split.png ] || fail "preview --error-against wrote an image for a differently split example"
  expect 0 "" "$bin" preview model.glb --error-against arm/examples/000.glb --torques 10 -o ok.png
else
  echo "NOTE: torqueskin-preview not built: preview --error-against not checked"
fi

[ "$status" = 0 ] && echo "ok: inputs registered and read as regular files"
exit "$status"
