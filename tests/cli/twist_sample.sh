#!/usr/bin/env bash
# `synth twist` (samples/README.md "The twist sample"): the same arguments give the same bytes (two
# runs, every file cmp'd), and the default fit frees at least 40% of the welded vertices (the LBS
# candy wrapper of the wrist twist), read from `bench --format json`. The test runs at a reduced
# size (TWIST_RINGS x TWIST_SEGMENTS, default 60 x 24), whose free fraction is representative of the
# full 160 x 64 sample (README "Measured results" gives both); TWIST_RINGS=0 TWIST_SEGMENTS=0 runs it
# at full size. Bad sizes are refused with exit 2 before anything is written.
# Usage: twist_sample.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -euo pipefail

bin="$1"
scratch="$3"
rings="${TWIST_RINGS:-60}"
segments="${TWIST_SEGMENTS:-24}"
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$scratch"
mkdir -p "$scratch"
for run in a b; do
  "$bin" --quiet synth twist --rings "$rings" --segments "$segments" -o "$scratch/$run" || fail "synth twist ($run)"
done
for f in manifest.json heldout.json heldout_parent.json rig.glb examples/029.glb heldout/009.glb heldout_parent/007.glb; do
  [ -f "$scratch/a/$f" ] || fail "synth twist wrote no $f"
done
[ "$(find "$scratch/a/examples" -name '*.glb' | wc -l)" -eq 30 ] || fail "expected 30 training examples"
[ "$(find "$scratch/a/heldout" -name '*.glb' | wc -l)" -eq 10 ] || fail "expected 10 held-out examples"
list_a="$(cd "$scratch/a" && find . -type f | LC_ALL=C sort)"
list_b="$(cd "$scratch/b" && find . -type f | LC_ALL=C sort)"
[ "$list_a" = "$list_b" ] || fail "the two runs wrote different file lists"
count=0
while IFS= read -r f; do
  cmp -s "$scratch/a/$f" "$scratch/b/$f" || fail "$f differs between two runs with the same arguments"
  count=$((count + 1))
done <<< "$list_a"
echo "twist: $count files identical across two runs"

# The wrist really twists: the examples record it, both signs, up to 85 degrees.
python3 - "$scratch/a" <<'PY' || fail "examples' twist"
import json, struct, sys
twists = []
for i in range(30):
    b = open(f"{sys.argv[1]}/examples/{i:03d}.glb", "rb").read()
    n = struct.unpack_from("<I", b, 12)[0]
    twists.append(json.loads(b[20:20 + n])["asset"]["extras"]["twist_deg"])
assert max(twists) == 85 and min(twists) == -85, twists
PY

"$bin" --quiet fit "$scratch/a/manifest.json" -o "$scratch/twist.glb" || fail "fit"
"$bin" bench "$scratch/twist.glb" --frames 2 --repetitions 1 --format json > "$scratch/bench.json" || fail "bench"
python3 - "$scratch/bench.json" <<'PY' || fail "the default fit of the twist sample should free at least 40% of the vertices"
import json, sys
j = json.load(open(sys.argv[1]))
print(f"twist: {j['free_vertices']} of {j['welded_vertices']} welded vertices free ({j['free_fraction']:.3f})")
assert j["free_fraction"] >= 0.4, j
PY

# Bad sizes: exit 2, a message naming the option, and no folder written.
for bad in "--rings 3" "--segments 5" "--angles 1" "--torques 1"; do
  set +e
  # shellcheck disable=SC2086
  "$bin" --quiet synth twist $bad -o "$scratch/bad" 2> "$scratch/bad.err"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "synth twist $bad: exit $rc, expected 2"
  grep -q -- "${bad% *}" "$scratch/bad.err" || fail "synth twist $bad: the message does not name the option: $(cat "$scratch/bad.err")"
  [ ! -e "$scratch/bad" ] || fail "synth twist $bad wrote files"
done
echo "twist: ok"
