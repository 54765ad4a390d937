#!/usr/bin/env bash
# The library's layers (docs/design.md "Layers"), checked on the sources: the model layer stands on
# nothing but util/; fit/ builds a model and runtime/ evaluates one, and neither includes the other;
# the runtime target's folders never reach into the fitting, lint or tool folders.
# Args: $1 torqueskin binary (unused), $2 source dir, $3 scratch dir (unused).
set -euo pipefail
src="$2/libtorqueskin/src"
status=0
# forbid FOLDER INCLUDED...: no file under src/FOLDER includes "INCLUDED/...".
forbid() {
  local folder="$1"; shift
  local bad hits
  for bad in "$@"; do
    if hits=$(grep -n "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"$bad/" -r "$src/$folder"); then
      echo "FAIL: $folder/ must not include $bad/ headers:"; echo "$hits"; status=1
    fi
  done
}
runtime_side=(model mesh skeleton io issues extension animation runtime util)
forbid model mesh skeleton io issues extension runtime fit lint eval stats synth
forbid runtime fit lint eval stats synth
forbid fit runtime lint eval stats synth
forbid lint fit eval stats synth
for f in mesh skeleton io issues extension animation util; do forbid "$f" fit runtime lint eval stats synth; done
# The runtime target's own folders may include io/ only for the reader's files (the manifest and the
# Draco encoder are the fit target's).
for f in "${runtime_side[@]}"; do
  if hits=$(grep -n '#include "io/\(manifest\|draco_compress\)\.h"' -r "$src/$f" --exclude='manifest.*' --exclude='draco_compress.*'); then
    echo "FAIL: $f/ is in the runtime target and must not include the fit target's io headers:"; echo "$hits"; status=1
  fi
done
[ "$status" = 0 ] && echo "ok: layering holds"
exit "$status"
