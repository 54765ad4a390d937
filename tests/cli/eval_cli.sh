#!/usr/bin/env bash
# `torqueskin eval` on samples/leg: the nine cells' CSV has the documented columns and one row per
# (cell, example, glTF vertex), and `torqueskin stats` on it reproduces eval's own ANOVA (unit
# vertex-example directly; unit vertex after averaging each vertex over the examples); the angle
# protocols and their errors; held-out sets of another rig are refused.
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
m="$src/samples/leg/manifest.json"

"$tsk" -q eval "$m" --unit vertex-example --csv "$work/errors.csv" --format json > "$work/eval_ve.json" || fail "eval --unit vertex-example"
"$tsk" -q eval "$m" --format json > "$work/eval_v.json" || fail "eval (unit vertex)"
"$tsk" -q eval "$m" > "$work/eval.txt" || fail "eval text"
grep -q "^Recommendation: --fr-degree [123] --fs-degree [123]" "$work/eval.txt" || fail "no recommendation line in the text output"
grep -q "^LBS " "$work/eval.txt" || fail "no LBS row in the text output"
grep -qx "fr_degree,fs_degree,example,vertex,sq_error" <<< "$(head -1 "$work/errors.csv")" || fail "CSV header: $(head -1 "$work/errors.csv")"
rows=$(($(wc -l < "$work/errors.csv") - 1))
[ "$rows" = $((9 * 30 * 1394)) ] || fail "CSV has $rows rows, expected 9 x 30 examples x 1394 glTF vertices"
"$tsk" stats "$work/errors.csv" --format json > "$work/stats_ve.json" || fail "stats on the CSV"
python3 - "$work/errors.csv" "$work/per_vertex.csv" <<'PY' || fail "averaging the CSV per vertex"
import csv, sys
from collections import defaultdict
s = defaultdict(float); n = defaultdict(int)
with open(sys.argv[1]) as f:
    for r in csv.DictReader(f):
        k = (r['fr_degree'], r['fs_degree'], int(r['vertex'])); s[k] += float(r['sq_error']); n[k] += 1
with open(sys.argv[2], 'w') as f:
    f.write('fr_degree,fs_degree,vertex,sq_error\n')
    for k in sorted(s): f.write('%s,%s,%d,%.17g\n' % (k[0], k[1], k[2], s[k] / n[k]))
PY
"$tsk" stats "$work/per_vertex.csv" --format json > "$work/stats_v.json" || fail "stats on the per-vertex CSV"
python3 - "$work" <<'PY' || fail "eval's ANOVA and stats' ANOVA disagree"
import json, sys, math
w = sys.argv[1]
def close(a, b, tol):
    if a is None or b is None: return a == b
    return abs(a - b) <= tol * max(abs(a), abs(b), 1e-300)
for unit, tol in (('ve', 1e-12), ('v', 1e-9)):
    e = json.load(open(f'{w}/eval_{unit}.json'))['anova']; s = json.load(open(f'{w}/stats_{unit}.json'))
    assert e['input']['n'] == s['input']['n'], (unit, e['input']['n'], s['input']['n'])
    for x, y in zip(e['anova'], s['anova']):
        for key in ('ss', 'df', 'ms', 'F', 'p'):
            assert close(x[key], y[key], tol), (unit, x['effect'], key, x[key], y[key])
    for x, y in zip(e['cells'], s['cells']):
        assert x['n'] == y['n'] and close(x['mean'], y['mean'], tol) and close(x['sd'], y['sd'], tol), (unit, x, y)
print('eval ANOVA == stats ANOVA (vertex-example and vertex)')
PY
# Held-out and k-fold protocols run, and a fold without an extreme torque is reported as skipped.
"$tsk" -q eval "$m" --heldout "$src/samples/leg/heldout.json" > "$work/heldout.txt" || fail "eval --heldout"
grep -q "held-out (10 examples" "$work/heldout.txt" || fail "held-out protocol line"
"$tsk" -q eval "$m" --protocol kfold=5 > "$work/kfold.txt" 2> "$work/kfold.err" || fail "eval --protocol kfold=5"
grep -q "2 of 5 folds skipped" "$work/kfold.txt" || fail "kfold=5 should skip the folds holding out the min and max torques"
# The angle protocols: extrapolate-angle=2 measures the 10 examples at the two largest angles (CSV
# rows for those only), leave-one-angle-out every example once in six folds, the baselines on the same rows.
"$tsk" -q eval "$m" --protocol extrapolate-angle=2 --csv "$work/extrapolate.csv" > "$work/extrapolate.txt" || fail "eval extrapolate-angle=2"
grep -q "protocol extrapolate-angle=2 (trained on 20 examples at torque-joint angles 0, 24, 48, 72 deg; measured on 10 at 96, 120 deg)" \
  "$work/extrapolate.txt" || fail "extrapolate-angle=2 protocol line: $(head -1 "$work/extrapolate.txt")"
grep -q "^pose-space corrective " "$work/extrapolate.txt" || fail "no baseline rows under extrapolate-angle=2"
rows=$(($(wc -l < "$work/extrapolate.csv") - 1))
[ "$rows" = $((9 * 10 * 1394)) ] || fail "extrapolate-angle=2 CSV has $rows rows, expected 9 x 10 examples x 1394 glTF vertices"
cut -d, -f3 "$work/extrapolate.csv" | tail -n +2 | sort -un | tr '\n' ' ' | grep -qx "$(seq -s ' ' 20 29) " ||
  fail "extrapolate-angle=2 CSV should hold examples 20..29 only"
"$tsk" -q eval "$m" --protocol leave-one-angle-out --format json > "$work/loao.json" || fail "eval leave-one-angle-out"
python3 - "$work/loao.json" <<'PY' || fail "leave-one-angle-out JSON"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["examples_measured"] == 30 and j["folds"] == 6, (j["examples_measured"], j["folds"])
angles = [f["test_angles_deg"][0] for f in j["fold_plan"]]
assert [round(a) for a in angles] == [0, 24, 48, 72, 96, 120], angles
assert all(f["test_examples"] == 5 and f["train_examples"] == 25 and not f["skipped"] for f in j["fold_plan"])
assert [m["method"] for m in j["methods"]][-3:] == ["torque-blind", "pose-space corrective", "LBS"]
PY
# Bad input: K not below the number of angles, a single angle, a held-out set of another rig or joint.
expect_error() {  # expect_error PATTERN -- COMMAND...
  local pattern="$1"; shift 2
  "$@" > "$work/err.out" 2> "$work/err.txt" && fail "expected an error from: $*"
  grep -q -- "$pattern" "$work/err.txt" || fail "error of '$*' should match '$pattern': $(cat "$work/err.txt")"
}
expect_error "$m: extrapolate-angle=K needs 1 <= K < 6" -- "$tsk" -q eval "$m" --protocol extrapolate-angle=6
expect_error "whole number K" -- "$tsk" -q eval "$m" --protocol extrapolate-angle=x
mkdir -p "$work/one_angle"
cp -r "$src/samples/leg/rig.glb" "$src/samples/leg/examples" "$work/one_angle/"
python3 - "$m" "$work/one_angle/manifest.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["examples"] = j["examples"][:5]  # angle 0 at every torque
json.dump(j, open(sys.argv[2], "w"), indent=2)
PY
expect_error "one_angle/manifest.json: --protocol leave-one-angle-out holds out whole torque-joint angles, but every example" -- \
  "$tsk" -q eval "$work/one_angle/manifest.json" --protocol leave-one-angle-out
# The maximum torque only at the largest angle: leave-one-angle-out skips (and lists) the fold holding
# that angle out; extrapolate-angle=1 has no fold left and stops.
mkdir -p "$work/max_one_angle"
cp -r "$src/samples/leg/rig.glb" "$src/samples/leg/examples" "$work/max_one_angle/"
python3 - "$m" "$work/max_one_angle/manifest.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for e in j["examples"][:25]:  # angles 0..96 deg
    if e["torque"] == j["torque"]["max"]:
        e["torque"] = 0.9 * j["torque"]["max"]
json.dump(j, open(sys.argv[2], "w"), indent=2)
PY
"$tsk" -q eval "$work/max_one_angle/manifest.json" --protocol leave-one-angle-out > "$work/skip.txt" || fail "leave-one-angle-out with a skipped fold"
grep -q "(1 of 6 folds skipped: fold 5: no training example at the maximum torque)" "$work/skip.txt" ||
  fail "the skipped fold is not listed: $(head -1 "$work/skip.txt")"
expect_error "max_one_angle/manifest.json: no fold of --protocol extrapolate-angle=1 could be fitted (fold 0: no training example at the maximum torque)" -- \
  "$tsk" -q eval "$work/max_one_angle/manifest.json" --protocol extrapolate-angle=1
arm="$src/samples/arm/manifest.json"
expect_error "samples/leg/heldout.json: not a held-out set for the rig of $arm: it has glTF vertices 1394" -- \
  "$tsk" -q eval "$arm" --heldout "$src/samples/leg/heldout.json"
mkdir -p "$work/other_joint"
cp -r "$src/samples/arm/rig.glb" "$src/samples/arm/heldout" "$work/other_joint/"
sed 's/"joint": "elbow"/"joint": "wrist"/' "$src/samples/arm/heldout.json" > "$work/other_joint/heldout.json"
expect_error "other_joint/heldout.json: not a held-out set .*torque joint 'wrist'" -- \
  "$tsk" -q eval "$arm" --heldout "$work/other_joint/heldout.json"
expect_error "does not combine with --protocol loo" -- "$tsk" -q eval "$m" --heldout "$src/samples/leg/heldout.json" --protocol loo
# fit --fr-degree auto --fs-degree auto picks eval's recommendation.
rec=$(grep "^Recommendation" "$work/eval.txt" | sed 's/Recommendation: --fr-degree \([123]\) --fs-degree \([123]\).*/\1 \2/')
"$tsk" fit "$m" -o "$work/auto.glb" --fr-degree auto --fs-degree auto 2> "$work/auto.err" || fail "fit auto"
grep -q "auto degrees.*f_r ${rec% *}, f_s ${rec#* }" "$work/auto.err" || fail "fit auto chose differently from eval ($rec): $(cat "$work/auto.err")"
echo "eval CLI OK"
