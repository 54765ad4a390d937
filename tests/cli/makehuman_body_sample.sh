#!/usr/bin/env bash
# samples/makehuman_body (the MakeHuman body with eight torque channels: shoulders, elbows, knees,
# ankles; see its README): generate it from ../shared/data/MakeHuman_MPFB2 twice and compare byte for
# byte, check the multi-channel manifests, the design and the example files (check_body_sample.py),
# inspect the rig and a few examples, run the Khronos validator on the rig and one example when it is
# installed (cli_schema_and_validator installs it), and time the generation. The sample is not shipped
# (about 27 MB): without the data folder the test skips (exit 77).
# Usage: makehuman_body_sample.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
data="$src/../shared/data/MakeHuman_MPFB2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
generated() { (cd "$1" && find . -type f | LC_ALL=C sort); }
same_tree() {
  [ "$(generated "$1")" = "$(generated "$2")" ] || { diff <(generated "$1") <(generated "$2") >&2; return 1; }
  while IFS= read -r f; do cmp -s "$1/$f" "$2/$f" || { echo "differs: $f" >&2; return 1; }; done < <(generated "$1")
}

if [ ! -d "$data" ]; then
  [ "${TSK_REQUIRE_SHARED_DATA:-0}" = 1 ] && fail "$data not found, and TSK_REQUIRE_SHARED_DATA=1 requires it"
  echo "SKIP: $data not found"
  exit 77
fi

start=$(date +%s.%N)
"$tsk" synth makehuman --body --data "$data" -o "$work/a" 2>"$work/synth.txt" || fail "synth makehuman --body: $(cat "$work/synth.txt")"
end=$(date +%s.%N)
cat "$work/synth.txt"
echo "generation: $(python3 -c "print(f'{$end - $start:.2f}')") s wall; sample: $(du -sb "$work/a" | cut -f1) bytes in $(generated "$work/a" | wc -l) files"

# A second run is byte-identical; a non-empty -o is refused without --force, and --force rewrites it unchanged.
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" || fail "synth makehuman --body (second run)"
same_tree "$work/a" "$work/b" || fail "two runs of synth makehuman --body differ"
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" 2>"$work/refused.txt"
rc=$?
[ "$rc" = 2 ] && grep -q "not empty" "$work/refused.txt" || fail "synth into a non-empty folder without --force: exit $rc, $(cat "$work/refused.txt")"
"$tsk" -q synth makehuman --body --data "$data" -o "$work/b" --force || fail "synth makehuman --body --force"
same_tree "$work/a" "$work/b" || fail "synth --force over the same sample changed it"
echo "deterministic: two runs and a --force rewrite are byte-identical"
# The files read under --data are inputs: -o the data folder itself is refused before anything is written.
cp -r "$data" "$work/mh_data"
"$tsk" -q synth makehuman --body --data "$work/mh_data" -o "$work/mh_data" --force 2>"$work/input.txt"
rc=$?
[ "$rc" = 2 ] && grep -q "is an input" "$work/input.txt" || fail "synth --body -o DATA: exit $rc, $(cat "$work/input.txt")"
[ ! -e "$work/mh_data/rig.glb" ] && [ ! -e "$work/mh_data/manifest.json" ] || fail "synth --body -o DATA wrote into the data folder"
diff -r "$data" "$work/mh_data" >/dev/null || fail "synth --body -o DATA changed the data folder"
# --body belongs to makehuman.
"$tsk" -q synth arm --body -o "$work/c" 2>/dev/null && fail "synth arm --body was accepted"

sample="$work/a"
python3 "$src/tests/cli/check_body_sample.py" "$sample" "$data" "$work/synth.txt" || fail "check_body_sample.py"

# The rig as the loader sees it (the one-arm sample's rig: 53 joints, 13,380 vertices, 8 influence slots).
"$tsk" inspect "$sample/rig.glb" --format json >"$work/inspect.json" 2>&1 || fail "inspect rig.glb: $(cat "$work/inspect.json")"
python3 - "$work/inspect.json" <<'PY' || fail "rig.glb is not the documented rig"
import json, sys
m = json.load(open(sys.argv[1]))["meshes"][0]
got = (m["mesh_name"], m["vertices"], m["welded_vertices"], m["triangles"], m["joint_sets"], m["max_influences"], len(m["joints"]), m["renormalized_vertices"])
assert got == ("body", 13380, 13380, 26756, 2, 6, 53, 0), got
PY
for f in examples/000.glb examples/059.glb heldout/019.glb; do
  "$tsk" inspect "$sample/$f" >"$work/inspect_example.txt" 2>&1 || fail "inspect $f: $(cat "$work/inspect_example.txt")"
done
echo "inspect: rig.glb and 3 examples load"

npm="$work/../npm"
if [ -d "$npm/node_modules/gltf-validator" ] && command -v node >/dev/null; then
  node "$src/tests/cli/run_gltf_validator.mjs" --modules "$npm" "$sample/rig.glb" "$sample/examples/000.glb" >"$work/validator.txt" 2>&1 ||
    fail "glTF-Validator: $(grep -E 'ERROR|WARNING' "$work/validator.txt" | head -5)"
  echo "glTF-Validator: no error or warning on rig.glb and examples/000.glb ($(grep -c INFO "$work/validator.txt") infos)"
else
  echo "NOTE: no gltf-validator in $npm (cli_schema_and_validator installs it): validation skipped"
fi

# ---- The several-channel fit (docs/method.md §13): fit, lint, and eval on heldout.json: the torque
# model's held-out MSE / LBS (issue target 0.005), beside pose-space correctives, and each channel's
# separability, printed for the log.
t0=$(date +%s.%N)
"$tsk" -q fit "$sample/manifest.json" -o "$work/fit.glb" 2>"$work/fit.txt" || fail "fit: $(cat "$work/fit.txt")"
t1=$(date +%s.%N)
"$tsk" lint "$work/fit.glb" >"$work/lint.txt" 2>&1 || fail "lint: $(tail -5 "$work/lint.txt")"
t2=$(date +%s.%N)
python3 -c "import sys; a, b, c = map(float, sys.argv[1:]); print(f'fit {b - a:.1f} s, lint {c - b:.1f} s (wall, at this machine\'s load)')" "$t0" "$t1" "$t2"
"$tsk" -q eval "$sample/manifest.json" --heldout "$sample/heldout.json" --format json >"$work/eval.json" 2>"$work/eval.txt" ||
  fail "eval --heldout: $(cat "$work/eval.txt")"
python3 - "$work/eval.json" <<'PY' || fail "held-out error"
import json, sys
j = json.load(open(sys.argv[1]))
r = j["mse_over_lbs"]
print(f"  held-out MSE / LBS: torque model {r['torque_model']:.4g}, pose-space correctives {r['pose_space_correctives']:.4g}")
for s in j["separation"]:
    print(f"  {s['channel']:<12} {s['triangles']:5d} triangles, alone at max: outside its triangles {100 * s['outside_over_peak']:.2f}% of its peak")
assert len(j["separation"]) == 8, "eight channels"
assert r["torque_model"] <= 0.005, f"torque model held-out MSE / LBS {r['torque_model']} above 0.005"
assert all(s["peak"] > 0 for s in j["separation"]), "a channel that moves nothing"
PY
echo "PASS"

# ---- preview (issue 15): the body at every channel's minimum, every channel's maximum and the left
# side loaded, side by side, and the heat map per channel (front and back rows), written as PPM (read
# back and checked here: the loaded side, each channel's side and limb) and as PNG (to look at).
if [ -x "$(dirname "$tsk")/torqueskin-preview" ]; then
  t0=$(date +%s.%N)
  "$tsk" -q preview "$work/fit.glb" --builtin-font -o "$work/preview_torques.ppm" 2>"$work/preview.txt" || fail "preview: $(cat "$work/preview.txt")"
  t1=$(date +%s.%N)
  "$tsk" -q preview "$work/fit.glb" --channel-heat --builtin-font -o "$work/preview_heat.ppm" 2>"$work/preview.txt" ||
    fail "preview --channel-heat: $(cat "$work/preview.txt")"
  t2=$(date +%s.%N)
  for f in torques heat; do
    args=(); [ "$f" = heat ] && args=(--channel-heat)
    "$tsk" -q preview "$work/fit.glb" "${args[@]}" -o "$work/preview_$f.png" || fail "preview -o preview_$f.png"
  done
  python3 -c "import sys; a, b, c = map(float, sys.argv[1:]); print(f'preview: torque sheet {b - a:.1f} s, channel heat {c - b:.1f} s (wall)')" "$t0" "$t1" "$t2"
  python3 - "$work/preview_torques.ppm" "$work/preview_heat.ppm" "$sample/manifest.json" <<'PY' || fail "the preview images do not show what they claim"
import json, sys

def ppm(path):
    data = open(path, "rb").read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6" and parts[3] == b"255", path
    w, h = int(parts[1]), int(parts[2])
    px = parts[4]
    assert len(px) == 3 * w * h, path
    return w, h, lambda x, y: px[3 * (y * w + x):3 * (y * w + x) + 3]

def centre(get, x0, x1, y0, y1):
    """Mid x of the body's extent (non-white pixels) in rows y0..y1 of a panel."""
    xs = [x for y in range(y0, y1, 4) for x in range(x0, x1) if min(get(x, y)) < 235]
    return 0.5 * (min(xs) + max(xs))

# Torque sheet: 3 panels of 256 x 480; warm tint = red well above blue.
w, h, get = ppm(sys.argv[1])
assert (w, h) == (3 * 256, 480), (w, h)
warm = [[(x, y) for y in range(h) for x in range(256 * k, 256 * (k + 1)) if get(x, y)[0] > get(x, y)[2] + 40] for k in range(3)]
mid = [centre(get, 256 * k, 256 * (k + 1), 200, 440) for k in range(3)]
assert not warm[0], "the all-minimum panel (the reference) is tinted"
right = lambda k: sum(x > mid[k] for x, _ in warm[k])
assert right(1) > 100 and len(warm[1]) - right(1) > 100, f"all-maximum: warm pixels {right(1)} right, {len(warm[1]) - right(1)} left"
assert len(warm[2]) > 100 and right(2) >= 0.98 * len(warm[2]), f"left side loaded: {right(2)} of {len(warm[2])} warm pixels on the body's left"
print(f"  torque sheet: warm pixels all-max {len(warm[1])}, left loaded {len(warm[2])} ({100 * right(2) / len(warm[2]):.1f}% on the body's left)")

# Channel heat: 8 channels x (front, back) rows + a 110-px colour bar; hot = viridis' top end (green over blue).
w, h, get = ppm(sys.argv[2])
joints = [c["joint"] for c in json.load(open(sys.argv[3]))["torques"]]
assert (w, h) == (256 * len(joints) + 110, 2 * 480), (w, h)
cell = (h - 18) // 2
for k, joint in enumerate(joints):
    left = joint.endswith("_l")
    arm = joint.startswith(("upperarm", "lowerarm"))
    ys = []
    for row in range(2):
        x0, y0 = 256 * k, row * cell
        mid = centre(get, x0, x0 + 256, y0 + 200, y0 + 440)
        hot = [(x, y) for y in range(y0, y0 + cell) for x in range(x0, x0 + 256)
               if get(x, y)[1] > 80 and get(x, y)[1] > 1.3 * get(x, y)[2]]
        if len(hot) < 10:
            continue
        mx = sum(x for x, _ in hot) / len(hot)
        # Front row: the body's left is the image's right; back row: its left.
        on_left = mx > mid if row == 0 else mx < mid
        assert on_left == left, f"{joint}: hot pixels on the wrong side ({'front' if row == 0 else 'back'} row)"
        ys.append(sum(y for _, y in hot) / len(hot) - y0)
    assert ys, f"{joint}: no hot pixels in either row"
    assert (max(ys) < 230) if arm else (min(ys) > 230), f"{joint}: hot pixels at rows {ys}, not on its limb"
print(f"  channel heat: {len(joints)} channels, each hot on its own side and limb")
PY
  echo "preview: $work/preview_torques.png, $work/preview_heat.png"
else
  echo "NOTE: torqueskin-preview not built: preview skipped"
fi
echo "PASS (with preview)"
