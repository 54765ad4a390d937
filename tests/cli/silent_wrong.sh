#!/usr/bin/env bash
# Inputs that once gave silently wrong results (make_silent_wrong_corpus.py): pose and example files
# lacking skin joints, non-finite inputs, results that overflow, fitted assets another tool edited. Every
# command that takes such a file (pose, inspect, bench, lint, preview, fit, eval, synth --from; the
# roles in the generator) must exit 1 (README's exit rule) with a message naming the file and the
# cause and no library text, writing no output.
# Then --missing-joints rest accepts the missing joints at rest, with a warning.
# Usage: silent_wrong.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail

# shellcheck source=cli_test_common.sh
source "${BASH_SOURCE%/*}/cli_test_common.sh"
tiny_arm "$scratch/valid.glb"
make_corpus make_silent_wrong_corpus.py

# shellcheck source=manifest_with.sh
source "$src/tests/cli/manifest_with.sh"

# expect_refusal NAME EXPECT OUTFILE COMMAND...: exit 1, names the file and EXPECT, no library text, no
# OUTFILE (a file or a folder). Counts the runs in `checked`.
expect_refusal() {
  local name=$1 expect=$2 outfile=$3
  shift 3
  rm -rf "$outfile"
  local out rc want=${EXPECT_RC:-1}  # 1: bad content; EXPECT_RC=2 for a bad option
  out=$(timeout 60 "$@" 2>&1 < /dev/null)
  rc=$?
  checked=$((checked + 1))
  local what="$name: ${*:2}"
  [ "$rc" = "$want" ] || { fail "$what: exit $rc, expected $want"; echo "$out" | tail -3 >&2; }
  grep -qF -- "$name" <<< "$out" || { fail "$what: the message does not name the file"; echo "$out" | tail -3 >&2; }
  grep -qF -- "$expect" <<< "$out" || { fail "$what: the message lacks '$expect'"; echo "$out" | tail -3 >&2; }
  ! grep -qE "$library_text" <<< "$out" || { fail "$what: library text in the message"; echo "$out" | tail -3 >&2; }
  [ ! -e "$outfile" ] || fail "$what: wrote $outfile"
}

# Each role is a kind of file; the file goes to every command that takes that kind.
cases=0
# said COMMAND: the text COMMAND's message must contain, the case's or the COMMAND=TEXT in its $other.
said() {
  local pair pairs
  IFS=';' read -ra pairs <<< "$other"
  for pair in "${pairs[@]}"; do [ "${pair%%=*}" = "$1" ] && { echo "${pair#*=}"; return; }; done
  echo "$expect"
}

while IFS='|' read -r name roles expect other; do
  [ -z "$name" ] && continue
  file="$scratch/corpus/$name"
  o="$scratch/out_$name.glb"
  cases=$((cases + 1))
  for role in ${roles//,/ }; do
    case $role in
      pose)
        expect_refusal "$name" "$(said pose)" "$o" "$bin" pose "$scratch/valid.glb" --pose "$file" --torque 10 -o "$o"
        [ "$have_preview" = 0 ] || expect_refusal "$name" "$(said preview)" "$o.png" "$bin" preview "$scratch/valid.glb" --pose "$file" -o "$o.png"
        ;;
      model)
        expect_refusal "$name" "$(said pose)" "$o" "$bin" pose "$file" --pose "$scratch/arm/examples/000.glb" --torque 10 -o "$o"
        expect_refusal "$name" "$(said inspect)" "$o" "$bin" inspect "$file"
        expect_refusal "$name" "$(said bench)" "$o" "$bin" bench "$file" --frames 2 --repetitions 1
        expect_refusal "$name" "$(said lint)" "$o" "$bin" lint "$file"
        [ "$have_preview" = 0 ] || expect_refusal "$name" "$(said preview)" "$o.png" "$bin" preview "$file" -o "$o.png"
        ;;
      rig | example)
        manifest_with "$role" "$file" "$scratch/m_$role.json"
        expect_refusal "$name" "$(said fit)" "$o" "$bin" -q fit "$scratch/m_$role.json" -o "$o"
        expect_refusal "$name" "$(said eval)" "$o" "$bin" -q eval "$scratch/m_$role.json" --fr-degree 1 --fs-degree 1
        [ "$role" = example ] || expect_refusal "$name" "$(said synth)" "$scratch/synth_out" "$bin" -q synth --from "$file" -o "$scratch/synth_out"
        ;;
      preview) [ "$have_preview" = 0 ] || expect_refusal "$name" "$(said preview)" "$o.png" "$bin" preview "$scratch/valid.glb" --pose "$file" -o "$o.png" ;;
      *) fail "$name: unknown role $role" ;;
    esac
  done
done < "$scratch/cases.txt"
# 15 cases: 5 pose files (1 run each), 7 models (4), 7 rigs (3), 5 examples (2); with torqueskin-preview
# 5 + 7 more runs and the 1 preview-only case.
wanted=64
[ "$have_preview" = 1 ] && wanted=77
[ "$cases" -ge 15 ] || fail "only $cases cases (15 wanted)"
[ "$checked" = "$wanted" ] || fail "$checked runs ($wanted wanted)"
runs=$checked

# The missing-joints messages say what to do.
out=$("$bin" pose "$scratch/valid.glb" --pose "$scratch/corpus/joint_renamed.glb" --torque 10 -o "$scratch/p.glb" 2>&1)
grep -qF -- "--missing-joints rest" <<< "$out" || fail "the missing-joints error does not name --missing-joints rest"
grep -qF "'" <<< "$out" || fail "the missing-joints error does not name the missing joint"

# The opt-in: --missing-joints rest accepts them, with a warning, on pose, fit and eval.
out=$("$bin" pose "$scratch/valid.glb" --pose "$scratch/corpus/joint_renamed.glb" --torque 10 -o "$scratch/rest.glb" --missing-joints rest 2>&1) ||
  fail "pose --missing-joints rest refused: $out"
grep -qF "kept at their rest transform" <<< "$out" || fail "pose --missing-joints rest gave no warning"
[ -s "$scratch/rest.glb" ] || fail "pose --missing-joints rest wrote nothing"
manifest_with example "$scratch/corpus/joint_renamed.glb" "$scratch/m_rest.json"
out=$("$bin" fit "$scratch/m_rest.json" -o "$scratch/rest_fit.glb" --missing-joints rest 2>&1) || fail "fit --missing-joints rest refused: $out"
grep -qF "kept at their rest transform" <<< "$out" || fail "fit --missing-joints rest gave no warning"
"$bin" -q eval "$scratch/m_rest.json" --fr-degree 1 --fs-degree 1 --missing-joints rest > /dev/null 2>&1 || fail "eval --missing-joints rest refused"
out=$("$bin" pose "$scratch/valid.glb" --pose "$scratch/corpus/joint_renamed.glb" --torque 10 -o "$scratch/x.glb" --missing-joints maybe 2>&1)
[ "$?" = 2 ] || fail "--missing-joints maybe: expected exit 2 (bad arguments)"

# torqueskin-preview: --torques is capped, and a --job file is checked before anything is rendered.
if [ "$have_preview" = 1 ]; then
  many=$(seq -s, 0 16)
  EXPECT_RC=2 expect_refusal --torques "at most 16" "$scratch/many.png" "$bin" preview "$scratch/valid.glb" --torques "$many" -o "$scratch/many.png"
  job() {  # name json expect
    printf '%s' "$2" > "$scratch/$1.json"
    expect_refusal "$1.json" "$3" "$scratch/job.png" "$bin" preview --job "$scratch/$1.json"
  }
  tri='"positions":[0,0,0,1,0,0,0,1,0],"values":[0,1,2],"range":[0,2],"output":"'"$scratch"'/job.png"'
  job index_out_of_range '{"heatmaps":[{'"$tri"',"triangles":[0,1,3]}]}' "names vertex 3"
  job huge_position '{"heatmaps":[{"positions":[0,0,0,1e30,0,0,0,1,0],"triangles":[0,1,2],"values":[0,1,2],"range":[0,2],"output":"'"$scratch"'/job.png"}]}' "beyond 1e6 m"
  job short_values '{"heatmaps":[{"positions":[0,0,0,1,0,0,0,1,0],"triangles":[0,1,2],"values":[0],"range":[0,2],"output":"'"$scratch"'/job.png"}]}' "1 values for 3 vertices"
  job not_a_job '{"heatmaps":[{"positions":"none"}]}' "not a render job"
  job no_panels '{"plots":[{"panels":[],"output":"'"$scratch"'/job.png"}]}' "panels"
fi

echo "silent wrong results: $cases cases, $runs runs"
exit $status
