# Sourced by the CLI tests that run the binary on one tiny fitted arm (exit_codes, output_safety,
# silent_wrong, hostile_inputs, lint_corpus, input_registration, uri_confinement), so that their
# set-up cannot drift apart.
# Reads the sourcing script's arguments: TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR. Sets bin, src and
# scratch (emptied), have_preview (1 when torqueskin-preview is built beside the binary), status and
# checked (0) and library_text; defines fail, tiny_arm and make_corpus.
bin="$1"
src="$2"
scratch="$3"
rm -rf "$scratch"
mkdir -p "$scratch"

status=0
checked=0
# fail MESSAGE: reports a failed check and goes on, so that one run shows every failure.
fail() {
  echo "FAIL: $*" >&2
  status=1
}

# Text of a library, not ours, in a message (grep -E): an error that reached the user untranslated.
library_text='json\.exception|std::|bad_alloc|filesystem error|what\(\)|terminate called'

# `preview` is a separate binary, optional in the build; the tests skip its cases without it.
have_preview=0
[ -x "$(dirname "$bin")/torqueskin-preview" ] && have_preview=1

# tiny_arm MODEL [FIT_OPTION...]: synthesises the 8x8 arm in $scratch/arm and fits it to MODEL. Without
# them nothing else can be tested, so a failure ends the script.
tiny_arm() {
  local model=$1
  shift
  "$bin" --quiet synth arm --rings 8 --segments 8 -o "$scratch/arm" > /dev/null || { echo "FAIL: synth arm" >&2; exit 1; }
  "$bin" --quiet fit "$scratch/arm/manifest.json" "$@" -o "$model" || { echo "FAIL: fit" >&2; exit 1; }
}

# make_corpus GENERATOR: runs tests/cli/GENERATOR on $scratch/valid.glb, writing $scratch/corpus and
# its case list $scratch/cases.txt; a failure ends the script.
make_corpus() {
  python3 "$src/tests/cli/$1" "$scratch/valid.glb" "$scratch/corpus" > "$scratch/cases.txt" || { echo "FAIL: $1" >&2; exit 1; }
}
