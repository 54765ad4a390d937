#!/usr/bin/env bash
# Cross-checks `torqueskin eval --paired` (paired per-vertex t-tests of every cell against the best,
# Holm-adjusted) against scipy.stats.ttest_rel and statsmodels' multipletests on eval's own CSV.
# Args: $1 torqueskin binary, $2 source dir, $3 scratch dir. The Python environment is the one
# pyvenv.sh makes in $3/../pyvenv, shared with stats_vs_statsmodels.
set -euo pipefail
bin=$1
src=$2
work=$3
# shellcheck source=pyvenv.sh
source "${BASH_SOURCE%/*}/pyvenv.sh"
pyvenv "$work"
exec "$venv/bin/python" "$src/tests/cli/paired_crosscheck.py" "$bin" "$src" "$work"
