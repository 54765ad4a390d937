#!/usr/bin/env bash
# CTest cli_schema_and_validator: the outputs of `torqueskin fit` checked with independent tools.
#
#   schema_and_validator.sh TORQUESKIN SOURCE_DIR SCRATCH_DIR
#
# Inputs: the arm and leg limbs from `torqueskin synth` (into SCRATCH_DIR), and SOURCE_DIR/samples/arm
# and SOURCE_DIR/samples/leg when their manifests exist. Each is fitted to .glb, .gltf (+ .bin) and, with
# --formulation paper and with --formulation rest, .glb. Then:
#   (a) every TSK_torque_skinning object validates against schemas/node.TSK_torque_skinning.schema.json
#       and every manifest against schemas/examples.schema.json (Python jsonschema, Draft 2020-12);
#       the conformance rules of schemas/README.md ("Validation") hold (tests/cli/check_tsk_conformance.py);
#   (b) the Khronos glTF-Validator (npm gltf-validator 2.0.0-dev.3.10) reports no error and no warning
#       on the rigs and on every output (its infos are printed; UNSUPPORTED_EXTENSION and UNUSED_OBJECT
#       are expected);
#   (c) fitting again (also with --threads 1) gives byte-identical files; .glb and .gltf hold the same asset;
#   (d) the inputs (manifest, rig, examples) are not modified, and each output is the rig kept as it
#       was plus the extension;
#   (e) the "Evaluation" section of schemas/README.md, implemented independently
#       (tests/cli/tsk_spec_eval.py), reproduces `torqueskin pose`.
# Tools are installed once beside the scratch folder: SCRATCH_DIR/../pyvenv (jsonschema) and
# SCRATCH_DIR/../npm (gltf-validator). Exit status 0 when every check passes, 1 otherwise.
set -u -o pipefail
export PYTHONDONTWRITEBYTECODE=1  # no __pycache__ in the source tree

if [ $# -ne 3 ]; then
  echo "usage: $0 TORQUESKIN SOURCE_DIR SCRATCH_DIR" >&2
  exit 2
fi
TSK=$1
SRC=$2
WORK=$3
HERE="$SRC/tests/cli"
SCHEMAS="$SRC/schemas"
mkdir -p "$WORK" || exit 1
TOOLS=$(cd "$WORK/.." && pwd)
PYVENV="$TOOLS/pyvenv"
NPMDIR="$TOOLS/npm"
VALIDATOR_VERSION=2.0.0-dev.3.10

FAILURES=0
fail() {
  echo "FAIL: $*"
  FAILURES=$((FAILURES + 1))
}
die() {
  echo "FAIL: $*"
  exit 1
}
section() { echo; echo "== $*"; }

# --- tools (installed once; a lock keeps parallel ctest runs from installing twice) -----------------------
section "tools"
command -v python3 >/dev/null || die "python3 is not installed"
command -v node >/dev/null || die "node is not installed (Node 20 + npm are needed for the Khronos glTF-Validator)"
command -v npm >/dev/null || die "npm is not installed"
[ -x "$TSK" ] || die "$TSK: the torqueskin binary does not exist (build the torqueskin_cli target)"
exec 9>"$TOOLS/.schema_and_validator.lock"
flock 9 2>/dev/null || true
if ! "$PYVENV/bin/python" -c "import jsonschema" 2>/dev/null; then
  echo "creating $PYVENV with jsonschema"
  python3 -m venv "$PYVENV" || die "python3 -m venv $PYVENV failed (Debian: apt-get install python3-venv)"
  "$PYVENV/bin/pip" install --quiet --disable-pip-version-check jsonschema ||
    die "pip install jsonschema failed (is the Python package index reachable?)"
fi
"$PYVENV/bin/python" -c "from jsonschema import Draft202012Validator" ||
  die "the jsonschema in $PYVENV has no Draft202012Validator (need jsonschema >= 4.0)"
installed=$(node -e "try{console.log(require('$NPMDIR/node_modules/gltf-validator/package.json').version)}catch(e){}" 2>/dev/null)
if [ "$installed" != "$VALIDATOR_VERSION" ]; then
  echo "installing gltf-validator@$VALIDATOR_VERSION into $NPMDIR"
  mkdir -p "$NPMDIR" || die "cannot create $NPMDIR"
  (cd "$NPMDIR" && npm install "gltf-validator@$VALIDATOR_VERSION" --no-audit --no-fund --silent) ||
    die "npm install gltf-validator@$VALIDATOR_VERSION failed (is the npm registry reachable?)"
fi
flock -u 9 2>/dev/null || true
PY="$PYVENV/bin/python"
echo "python: $("$PY" -c 'import sys, importlib.metadata as m; print(sys.version.split()[0], "jsonschema", m.version("jsonschema"))')"
echo "node: $(node --version), gltf-validator $VALIDATOR_VERSION"

# --- inputs -------------------------------------------------------------------------------------------
section "inputs"
NAMES=()
declare -A MANIFEST
for limb in arm leg; do
  rm -rf "$WORK/synth_$limb"
  if "$TSK" -q synth "$limb" -o "$WORK/synth_$limb"; then
    NAMES+=("synth_$limb")
    MANIFEST[synth_$limb]="$WORK/synth_$limb/manifest.json"
  else
    fail "torqueskin synth $limb -o $WORK/synth_$limb failed"
  fi
  if [ -f "$SRC/samples/$limb/manifest.json" ]; then
    NAMES+=("samples_$limb")
    MANIFEST[samples_$limb]="$SRC/samples/$limb/manifest.json"
  fi
done
[ ${#NAMES[@]} -gt 0 ] || die "no input to fit"
for n in "${NAMES[@]}"; do echo "$n: ${MANIFEST[$n]}"; done

# Every file a manifest names (plus the manifest), for the "inputs not modified" check.
manifest_inputs() {
  "$PY" - "$1" <<'EOF'
import json, os, sys
m = sys.argv[1]
d = os.path.dirname(os.path.abspath(m))
j = json.load(open(m))
print(m)
print(os.path.join(d, j["rig"]))
for e in j["examples"]:
    print(os.path.join(d, e["file"]))
EOF
}
rig_of() { "$PY" -c 'import json, os, sys; m = sys.argv[1]; print(os.path.join(os.path.dirname(os.path.abspath(m)), json.load(open(m))["rig"]))' "$1"; }

declare -A BEFORE
for n in "${NAMES[@]}"; do
  list=$(manifest_inputs "${MANIFEST[$n]}") || { fail "$n: cannot read ${MANIFEST[$n]}"; continue; }
  BEFORE[$n]=$(echo "$list" | xargs -d '\n' sha256sum) || fail "$n: cannot hash the inputs of ${MANIFEST[$n]}"
done

# --- fit ------------------------------------------------------------------------------------------------
section "fit"
OUTPUTS=()
declare -A OUT_RIG
fit() {  # fit NAME OUTPUT [fit options...]
  local name=$1 out=$2
  shift 2
  if "$TSK" -q fit "${MANIFEST[$name]}" -o "$out" "$@"; then
    echo "fitted $name -> $out $*"
    return 0
  fi
  fail "torqueskin fit ${MANIFEST[$name]} -o $out $* failed"
  return 1
}
for n in "${NAMES[@]}"; do
  rm -rf "$WORK/$n.out" "$WORK/$n.again" "$WORK/$n.j1"
  mkdir -p "$WORK/$n.out" "$WORK/$n.again" "$WORK/$n.j1"
  rig=$(rig_of "${MANIFEST[$n]}")
  for variant in "$n.glb" "$n.gltf" "${n}_paper.glb" "${n}_rest.glb" "${n}_restlin.glb"; do
    opts=()
    [[ $variant == *_paper.glb ]] && opts=(--formulation paper)
    [[ $variant == *_rest.glb ]] && opts=(--formulation rest)
    [[ $variant == *_restlin.glb ]] && opts=(--formulation rest-linear)
    if fit "$n" "$WORK/$n.out/$variant" "${opts[@]}"; then
      OUTPUTS+=("$WORK/$n.out/$variant")
      OUT_RIG[$WORK/$n.out/$variant]=$rig
      # (c) determinism: the same command again, and single-threaded.
      for again in again j1; do
        extra=()
        [ "$again" = j1 ] && extra=(--threads 1)
        fit "$n" "$WORK/$n.$again/$variant" "${opts[@]}" "${extra[@]}" || continue
        files=("$variant")
        [[ $variant == *.gltf ]] && files+=("${variant%.gltf}.bin")
        for f in "${files[@]}"; do
          if cmp -s "$WORK/$n.out/$f" "$WORK/$n.$again/$f"; then
            echo "ok   deterministic: $n.out/$f == $n.$again/$f"
          else
            fail "(c) not deterministic: $WORK/$n.out/$f and $WORK/$n.$again/$f differ ($(cmp "$WORK/$n.out/$f" "$WORK/$n.$again/$f" 2>&1 | head -1))"
          fi
        done
      done
    fi
  done
done
[ ${#OUTPUTS[@]} -gt 0 ] || die "no fit succeeded"

# --- (a) JSON Schemas and the spec's conformance rules ------------------------------------------------------
section "(a) JSON Schemas"
schema_args=(--schemas "$SCHEMAS")
for o in "${OUTPUTS[@]}"; do schema_args+=(--asset "$o"); done
for n in "${NAMES[@]}"; do
  d=$(dirname "${MANIFEST[$n]}")
  for m in "$d"/manifest.json "$d"/heldout.json "$d"/heldout_parent.json; do
    [ -f "$m" ] && schema_args+=(--manifest "$m")
  done
done
"$PY" "$HERE/check_tsk_schema.py" "${schema_args[@]}" || fail "(a) schema validation failed (see above)"

section "(a) conformance rules of schemas/README.md"
"$PY" "$HERE/check_tsk_conformance.py" "${OUTPUTS[@]}" || fail "(a) an output breaks the Validation rules of schemas/README.md"

# --- (b) Khronos glTF-Validator --------------------------------------------------------------------------
section "(b) Khronos glTF-Validator"
rigs=()
for n in "${NAMES[@]}"; do rigs+=("$(rig_of "${MANIFEST[$n]}")"); done
node "$HERE/run_gltf_validator.mjs" --modules "$NPMDIR" "${rigs[@]}" "${OUTPUTS[@]}"
case $? in
  0) ;;
  1) fail "(b) the glTF-Validator reports errors or warnings (see above)" ;;
  *) fail "(b) the glTF-Validator could not run" ;;
esac

# --- (c) .glb and .gltf hold the same asset ------------------------------------------------------------------
section "(c) .glb and .gltf outputs agree"
for n in "${NAMES[@]}"; do
  [ -f "$WORK/$n.out/$n.glb" ] && [ -f "$WORK/$n.out/$n.gltf" ] || continue
  "$PY" "$HERE/check_fit_output.py" same "$WORK/$n.out/$n.glb" "$WORK/$n.out/$n.gltf" || fail "(c) $n: .glb and .gltf differ"
done

# --- (d) inputs untouched, rig preserved ----------------------------------------------------------------------
section "(d) inputs not modified; outputs keep the rig"
for n in "${NAMES[@]}"; do
  [ -n "${BEFORE[$n]:-}" ] || continue
  if echo "${BEFORE[$n]}" | sha256sum --quiet -c -; then
    echo "ok   $n: the manifest, rig and $(($(echo "${BEFORE[$n]}" | wc -l) - 2)) examples are unchanged"
  else
    fail "(d) $n: an input file was modified by torqueskin fit (see the sha256sum lines above)"
  fi
done
for o in "${OUTPUTS[@]}"; do
  "$PY" "$HERE/check_fit_output.py" preserved "${OUT_RIG[$o]}" "$o" || fail "(d) $o does not keep the rig as it was"
done

# --- (e) the spec's evaluation against torqueskin pose ----------------------------------------------------------
section "(e) schemas/README.md \"Evaluation\" vs torqueskin pose"
for o in "${OUTPUTS[@]}"; do
  [[ $o == *.glb ]] || continue
  rig=${OUT_RIG[$o]}
  d=$(dirname "$rig")
  # A held-out pose at its torque, and a training pose at a torque past the trained maximum.
  cases=$("$PY" - "$d" <<'EOF'
import json, os, sys
d = sys.argv[1]
out = []
if os.path.exists(os.path.join(d, "heldout.json")):
    e = json.load(open(os.path.join(d, "heldout.json")))["examples"][0]
    out.append((e["file"], e["torque"]))
m = json.load(open(os.path.join(d, "manifest.json")))
e = m["examples"][len(m["examples"]) // 2]
hi = max(x["torque"] for x in m["examples"])
out.append((e["file"], hi * 1.25 + 1))
for f, t in out:
    print(os.path.join(d, f), t)
EOF
  ) || { fail "(e) cannot pick poses for $o"; continue; }
  while read -r pose torque; do
    posed="$WORK/posed_$(basename "${o%.glb}")_$(basename "$pose")"
    if ! "$TSK" -q pose "$o" --pose "$pose" --torque "$torque" -o "$posed" 2>"$posed.stderr"; then
      cat "$posed.stderr"
      fail "(e) torqueskin pose $o --pose $pose --torque $torque failed"
      continue
    fi
    "$PY" "$HERE/tsk_spec_eval.py" "$o" --pose "$pose" --torque "$torque" --compare "$posed" ||
      fail "(e) the spec's evaluation does not reproduce torqueskin pose for $o at $pose, torque $torque"
  done <<<"$cases"
done

echo
if [ "$FAILURES" -ne 0 ]; then
  echo "schema_and_validator: $FAILURES check(s) failed"
  exit 1
fi
echo "schema_and_validator: all checks passed (${#OUTPUTS[@]} outputs)"
exit 0
