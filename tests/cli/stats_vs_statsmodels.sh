#!/usr/bin/env bash
# Cross-checks `torqueskin stats` (ANOVA SS/df/F/p, Scheffe p-values, cell statistics) against
# statsmodels and scipy on fixed-seed random designs, plus the text report and the error exits.
# Args: $1 torqueskin binary, $2 source dir, $3 scratch dir. The Python environment is created once
# in $3/../pyvenv and reused.
set -euo pipefail
bin=$1
src=$2
work=$3
# shellcheck source=pyvenv.sh
source "${BASH_SOURCE%/*}/pyvenv.sh"
pyvenv "$work"
exec "$venv/bin/python" "$src/tests/cli/stats_crosscheck.py" "$bin" "$work"
