#!/usr/bin/env bash
# A bounded libFuzzer run of lint_fuzzer. Seeds: a small fitted arm and every broken variant of it
# that tests/cli/make_lint_corpus.py writes (LINT_FUZZ_EXTRA_SEEDS adds more); the corpus the run
# grows is kept in WORK_DIR/corpus, so later runs continue from it. A crash, leak, sanitizer report
# or hang (10 s) fails the run and leaves the input in WORK_DIR/artifacts.
# Usage: run_lint_fuzzer.sh LINT_FUZZER TORQUESKIN SOURCE_DIR WORK_DIR [SECONDS (default 300)]
set -euo pipefail

fuzzer="$1"
bin="$2"
src="$3"
work="$4"
seconds="${5:-300}"
mkdir -p "$work/seeds" "$work/corpus" "$work/artifacts"

if [ ! -f "$work/seeds/valid.glb" ]; then
  # Small on purpose: every execution parses and evaluates the whole asset.
  "$bin" --quiet synth arm --rings 8 --segments 8 -o "$work/arm"
  "$bin" --quiet fit "$work/arm/manifest.json" -o "$work/valid.glb"
  python3 "$src/tests/cli/make_lint_corpus.py" "$work/valid.glb" "$work/seeds" > /dev/null
  cp "$work/valid.glb" "$work/seeds/valid.glb"
  # Its EXT_meshopt_compression copy, when tests/cli/meshopt_input.sh's npm tools are installed.
  npm_dir="${LINT_FUZZ_NPM:-$src/build/tests/npm}"
  if [ -d "$npm_dir/node_modules/meshoptimizer" ]; then
    node "$src/tests/cli/meshopt_pack_views.mjs" --modules "$npm_dir" "$work/valid.glb" "$work/seeds/valid_meshopt.glb" || true
  fi
fi
# More seeds (e.g. a Draco-compressed fit: LINT_FUZZ_EXTRA_SEEDS="a.glb b.glb").
for seed in ${LINT_FUZZ_EXTRA_SEEDS:-}; do cp "$seed" "$work/seeds/"; done

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 -dict="$src/tests/fuzz/gltf.dict" \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$work/seeds"
