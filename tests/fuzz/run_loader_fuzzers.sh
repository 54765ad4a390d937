#!/usr/bin/env bash
# Bounded libFuzzer runs of the loader fuzzers (fit_fuzzer, pose_fuzzer, inspect_fuzzer). Prepares
# their shared sample in WORK_DIR/base (a small synthesized arm, fitted, and a pose: what
# tests/fuzz/fuzz_inputs.h reads through TSK_FUZZ_BASE) and their seeds: every sample file with its
# selector byte, plus the lint corpus's broken variants of the fitted model for pose and inspect.
# A crash, leak, sanitizer report or hang (10 s) fails the run and leaves the input in
# WORK_DIR/artifacts/NAME. Corpora grow in WORK_DIR/corpus/NAME, so later runs continue from them.
# Every earlier finding is kept in tests/fuzz/regressions/NAME (the input that found it, named by
# its SHA-1): each is replayed once before the timed run, and seeds it.
# Usage: run_loader_fuzzers.sh BIN_DIR TORQUESKIN SOURCE_DIR WORK_DIR [SECONDS each (default 120)]
set -euo pipefail
bin_dir="$1"; tsk="$2"; src="$3"; work="$4"; seconds="${5:-120}"
base="$work/base"
if [ ! -f "$base/model.glb" ]; then
  rm -rf "$base" "$work/seeds"
  "$tsk" --quiet synth arm --rings 8 --segments 8 -o "$base"
  "$tsk" --quiet fit "$base/manifest.json" --formulation lbs-relative -o "$base/model.glb"
  cp "$base/heldout/000.glb" "$base/pose.glb"
  rm -rf "$base/heldout" "$base/heldout.json" "$base"/heldout_parent* 2>/dev/null || true
  mkdir -p "$work/seeds/fit" "$work/seeds/pose" "$work/seeds/inspect" "$work/lint-variants"
  # fit_fuzzer's files, in its kFiles order (fit_fuzzer.cpp): the selector byte, then the file.
  i=0
  for f in manifest.json rig.glb examples/000.glb examples/004.glb; do
    { printf "\\x$(printf %02x $i)"; cat "$base/$f"; } >"$work/seeds/fit/$i"
    i=$((i + 1))
  done
  { printf '\x00'; cat "$base/model.glb"; } >"$work/seeds/pose/model"
  { printf '\x01'; cat "$base/pose.glb"; } >"$work/seeds/pose/pose"
  python3 "$src/tests/cli/make_lint_corpus.py" "$base/model.glb" "$work/lint-variants" >/dev/null
  for v in "$work"/lint-variants/*; do
    { printf '\x00'; cat "$v"; } >"$work/seeds/pose/$(basename "$v")"
    { printf '\x01'; cat "$v"; } >"$work/seeds/pose/as-pose-$(basename "$v")"  # the rig's joint names, broken
    cp "$v" "$work/seeds/inspect/"
  done
  cp "$base/rig.glb" "$base/model.glb" "$work/seeds/inspect/"
fi
export TSK_FUZZ_BASE="$base"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=""
for name in fit pose inspect; do  # every fuzzer runs, whatever an earlier one found
  mkdir -p "$work/corpus/$name" "$work/artifacts/$name"
  regressions=()
  [ -d "$src/tests/fuzz/regressions/$name" ] && regressions=("$src/tests/fuzz/regressions/$name")
  if [ ${#regressions[@]} -gt 0 ]; then
    echo "== ${name}_fuzzer, the earlier findings"
    "$bin_dir/${name}_fuzzer" -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$work/artifacts/$name/" \
      "${regressions[0]}"/* || failed="$failed $name(regression)"
  fi
  echo "== ${name}_fuzzer, $seconds s"
  "$bin_dir/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 \
    -dict="$src/tests/fuzz/gltf.dict" -artifact_prefix="$work/artifacts/$name/" "$work/corpus/$name" "$work/seeds/$name" \
    ${regressions[@]+"${regressions[@]}"} || failed="$failed $name"
done
if [ -n "$failed" ]; then
  echo "FAIL: findings in:$failed (inputs under $work/artifacts/)" >&2
  exit 1
fi
