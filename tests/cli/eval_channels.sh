#!/usr/bin/env bash
# `torqueskin eval` of a several-channel manifest (docs/eval.md "Several torque channels"): samples/arm's
# examples under two channels (the elbow's torques as the sample has them, a shoulder channel whose
# torques cycle independently): the text has one degree-study section per channel and the per-channel
# summary line, the JSON one entry per channel, the CSV a channel column, and `torqueskin stats` on the
# CSV reproduces every channel's ANOVA as eval computed it (unit vertex-example); the angle protocols,
# --paired and --report are refused naming the reason; kfold skips the folds that miss a channel's end;
# `fit` refuses to write the shoulder channel, which moves no triangle.
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
cp -r "$src/samples/arm/rig.glb" "$src/samples/arm/examples" "$work/"
python3 - "$src/samples/arm/manifest.json" "$work/manifest.json" <<'PY' || fail "writing the two-channel manifest"
import json, sys
m = json.load(open(sys.argv[1]))
out = {"rig": m["rig"], "mesh": m["mesh"],
       "torques": [{"joint": "elbow", "min": 0, "max": 40, "unit": "N*m"}, {"joint": "shoulder", "min": 0, "max": 20, "unit": "N*m"}],
       "examples": [{"file": e["file"], "torque": {"elbow": e["torque"], "shoulder": 5 * ((i * 3 + i // 6) % 5)}}
                    for i, e in enumerate(m["examples"])]}
json.dump(out, open(sys.argv[2], "w"), indent=1)
PY
m="$work/manifest.json"

"$tsk" -q eval "$m" > "$work/eval.txt" || fail "eval: $(cat "$work/eval.txt")"
for c in elbow shoulder; do
  grep -q "^== channel '$c' (" "$work/eval.txt" || fail "no degree-study section for channel $c"
done
grep -q "^== channel 'elbow' ([0-9]* of [0-9]* active triangles; on [0-9]* of [0-9]* vertices: channel elbow's region) ==" "$work/eval.txt" ||
  fail "the elbow's section does not say how many vertices it measures: $(grep "^== channel 'elbow'" "$work/eval.txt")"
[ "$(grep -c '^Recommendation: --fr-degree [123] --fs-degree [123]' "$work/eval.txt")" -ge 2 ] || fail "fewer than two recommendations"
grep -q "^Per channel (in-sample): elbow f_r [123], f_s [123]; shoulder f_r [123], f_s [123]\." "$work/eval.txt" ||
  fail "no per-channel summary line: $(tail -2 "$work/eval.txt")"

"$tsk" -q eval "$m" --unit vertex-example --csv "$work/errors.csv" --format json > "$work/eval.json" || fail "eval --format json --csv"
[ "$(head -1 "$work/errors.csv")" = "channel,fr_degree,fs_degree,example,vertex,sq_error" ] || fail "CSV header: $(head -1 "$work/errors.csv")"
"$tsk" -q stats "$work/errors.csv" --format json > "$work/stats.json" || fail "stats on the several-channel CSV"
"$tsk" -q stats "$work/errors.csv" > "$work/stats.txt" || fail "stats text on the several-channel CSV"
grep -q "^== channel 'elbow' (" "$work/stats.txt" && grep -q "^== channel 'shoulder' (" "$work/stats.txt" || fail "stats text has no per-channel sections"
python3 - "$work/eval.json" "$work/stats.json" "$work/errors.csv" <<'PY' || fail "stats on the CSV differs from eval"
import json, sys, collections
e = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
study = e["degree_study"]
expected = study["channels"] + study["groups"]
names = [c["name"] for c in expected]
assert names[:2] == ["elbow", "shoulder"], names
assert [c["channel"] for c in s["channels"]] == names, ([c["channel"] for c in s["channels"]], names)
rows = collections.Counter(); vertices = collections.defaultdict(set)
for line in open(sys.argv[3]).read().splitlines()[1:]:
    f = line.split(","); rows[f[0]] += 1; vertices[f[0]].add(int(f[4]))
for c in expected:  # each channel's rows: its region only (the vertices its triangles touch)
    n = c["vertices_measured"]
    assert 0 < n <= c["vertices"] and len(vertices[c["name"]]) == n, (c["name"], n, c["vertices"], len(vertices[c["name"]]))
    assert n == c["vertices"] or c["triangles"] > 0, c["name"]
    assert rows[c["name"]] == 9 * 30 * n, (c["name"], rows[c["name"]], n)
    assert c["anova"]["input"]["n"] == 9 * 30 * n, (c["name"], c["anova"]["input"]["n"])
    assert c["recommendation"]["fr_degree"] in (1, 2, 3) and c["recommendation"]["fs_degree"] in (1, 2, 3)
for got, want in zip(s["channels"], expected):
    a, b = got["analysis"], want["anova"]
    assert a["input"]["n"] == b["input"]["n"], want["name"]
    for key in ("anova", "cells"):  # the same values in the same order: the same sums, bit for bit
        assert json.dumps(a[key], sort_keys=True) == json.dumps(b[key], sort_keys=True), (want["name"], key, a[key], b[key])
print("stats per channel == eval per channel:", ", ".join(names))
PY

# The protocols that hold out a torque joint's angles, --paired and --report are refused (exit 2).
for bad in "--protocol leave-one-angle-out" "--protocol extrapolate-angle=1" "--paired" "--report $work/r"; do
  "$tsk" -q eval "$m" $bad 2> "$work/refused.txt" > /dev/null
  rc=$?
  [ "$rc" = 2 ] || fail "eval $bad: exit $rc, expected 2"
  grep -q "2 torque channels" "$work/refused.txt" || fail "eval $bad: $(cat "$work/refused.txt")"
done
[ ! -e "$work/r" ] || fail "--report wrote a folder although refused"

# kfold=5: folds 0 and 4 hold out the elbow's minimum and maximum (angle-major, 5 torques per angle).
"$tsk" -q eval "$m" --protocol kfold=5 --format json > "$work/kfold.json" 2> "$work/kfold.err" || fail "eval kfold=5: $(cat "$work/kfold.err")"
python3 - "$work/kfold.json" <<'PY' || fail "kfold=5 plan"
import json, sys
d = json.load(open(sys.argv[1]))["degree_study"]
assert [k["fold"] for k in d["skipped_folds"]] == [0, 4], d["skipped_folds"]
assert "channel 'elbow'" in d["skipped_folds"][0]["reason"], d["skipped_folds"][0]
assert d["examples_measured"] == 18, d["examples_measured"]
PY
# --heldout: a held-out set with the same two channels is measured; one with other channels is refused naming it.
python3 - "$src/samples/arm/heldout.json" "$work/heldout2.json" "$src/samples/arm" <<'PY' || fail "writing the two-channel held-out manifest"
import json, os, sys
m = json.load(open(sys.argv[1]))
base = os.path.relpath(sys.argv[3], os.path.dirname(os.path.abspath(sys.argv[2])))
out = {"rig": os.path.join(base, m["rig"]), "mesh": m["mesh"],
       "torques": [{"joint": "elbow", "min": 0, "max": 40, "unit": "N*m"}, {"joint": "shoulder", "min": 0, "max": 20, "unit": "N*m"}],
       "examples": [{"file": os.path.join(base, e["file"]), "torque": {"elbow": e["torque"], "shoulder": 5 * (i % 5)}}
                    for i, e in enumerate(m["examples"])]}
json.dump(out, open(sys.argv[2], "w"), indent=1)
PY
"$tsk" -q eval "$m" --heldout "$work/heldout2.json" > "$work/heldout.txt" 2> "$work/heldout.err" || fail "eval --heldout: $(cat "$work/heldout.err")"
grep -q "^Degree study per channel: protocol held-out ([0-9]* examples of $work/heldout2.json)" "$work/heldout.txt" ||
  fail "held-out protocol line: $(grep '^Degree study' "$work/heldout.txt")"
"$tsk" -q eval "$m" --heldout "$src/samples/arm/heldout.json" > /dev/null 2> "$work/heldout1.err"
rc=$?
[ "$rc" = 1 ] && grep -q "samples/arm/heldout.json: has 1 torque channel, the training manifest 2; list the same channels in both" "$work/heldout1.err" ||
  fail "a one-channel held-out set: exit $rc, $(cat "$work/heldout1.err")"
# `fit` of the same manifest writes nothing: the shoulder channel moves no triangle, and its
# accessors would have count 0, which glTF forbids.
"$tsk" -q fit "$m" -o "$work/two.glb" > /dev/null 2> "$work/fit.err"
rc=$?
[ "$rc" = 1 ] && [ ! -e "$work/two.glb" ] && grep -q "two.glb: not written: torque channel 1 (joint 'shoulder') affects no triangle" "$work/fit.err" ||
  fail "fit with a channel that moves no triangle: exit $rc, $(cat "$work/fit.err")"
echo "eval_channels: OK"
