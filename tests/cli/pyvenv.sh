# Sourced by the tests that cross-check against Python's statistics packages (stats_vs_statsmodels,
# eval_paired_vs_scipy): one virtual environment, $WORK/../pyvenv, shared by both and created (with
# numpy, scipy, statsmodels and pandas) only when it is missing or lacks one of them.
# pyvenv WORK: creates WORK and the environment; sets venv to the environment's folder.
pyvenv() {
  mkdir -p "$1"
  venv="$1/../pyvenv"
  if ! "$venv/bin/python" -c 'import numpy, scipy, statsmodels, pandas' 2> /dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy statsmodels pandas
  fi
}
