#!/usr/bin/env bash
# Cross-checks `torqueskin eval --paired` (paired per-vertex t-tests of every cell against the best,
# Holm-adjusted) against scipy.stats.ttest_rel and statsmodels' multipletests on eval's own CSV.
# Args: $1 torqueskin binary, $2 source dir, $3 scratch dir. The Python environment is the one
# stats_vs_statsmodels creates in $3/../pyvenv (created here too when missing).
set -euo pipefail
bin=$1
src=$2
work=$3
mkdir -p "$work"
venv="$work/../pyvenv"
if ! "$venv/bin/python" -c 'import numpy, scipy, statsmodels, pandas' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy statsmodels pandas
fi
exec "$venv/bin/python" "$src/tests/cli/paired_crosscheck.py" "$bin" "$src" "$work"
