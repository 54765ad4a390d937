#!/usr/bin/env bash
# `torqueskin preview --animation CLIP --frames A:B:STEP` (issue 17): contact sheets of the arm sample
# with clips that tests/cli/preview_make_clip.py adds ("curl": the elbow from rest to the most flexed
# example and back over 3 s with the torque channel 0 -> 40 -> 0 N*m, LINEAR; "hold": the torque alone,
# STEP, at its maximum from 1 s). Read back as PPM: the grid (4 panels per row), the tint following the
# sampled torque (none at 0 and 3 s, most at 1.5 s), the sampling (t = 1 s and 2 s mirror each other:
# the same render), STEP holding its key, the clip chosen by index, determinism, and the refusals of
# bad ranges, bad clips and options that clash with a clip, none of which writes the sheet.
# Usage: preview_animation.sh TORQUESKIN_BINARY SOURCE_DIR SCRATCH_DIR
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
if [ ! -x "$(dirname "$tsk")/torqueskin-preview" ]; then echo "SKIP: torqueskin-preview not built (TSK_BUILD_RENDER=OFF)"; exit 0; fi

"$tsk" -q fit "$src/samples/arm/manifest.json" -o "$work/arm.glb" || fail "fit"
python3 "$src/tests/cli/preview_make_clip.py" "$work/arm.glb" "$src/samples/arm/examples" elbow "$work/clip.glb" || fail "adding the clips"
"$tsk" lint "$work/clip.glb" >"$work/lint.txt" 2>&1 || fail "lint of the arm with clips: $(cat "$work/lint.txt")"
sheet() { "$tsk" -q preview "$work/clip.glb" --builtin-font "$@"; }

sheet --animation curl --frames 0:3:0.5 -o "$work/curl.ppm" 2>"$work/err.txt" || fail "preview --animation curl: $(cat "$work/err.txt")"
sheet --animation curl --frames 0:3:0.5 -o "$work/curl.png" || fail "preview --animation curl -o curl.png"
sheet --animation 0 --frames 0:3:0.5 -o "$work/curl_by_index.ppm" || fail "preview --animation 0"
cmp -s "$work/curl.ppm" "$work/curl_by_index.ppm" || fail "--animation 0 and --animation curl differ (or two runs are not byte-identical)"
sheet --animation hold --frames 0:2:0.5 -o "$work/hold.ppm" || fail "preview --animation hold"
sheet --animation curl -o "$work/default.ppm" || fail "preview --animation curl without --frames"

python3 - "$work/curl.ppm" "$work/hold.ppm" "$work/default.ppm" <<'PY' || fail "the contact sheets do not show the clips"
import sys

def ppm(path):
    data = open(path, "rb").read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b"P6" and parts[3] == b"255", path
    w, h = int(parts[1]), int(parts[2])
    assert len(parts[4]) == 3 * w * h, path
    return w, h, parts[4]

def panels(path, n, columns=4, pw=256, ph=320, lines=2):
    w, h, px = ppm(path)
    rows = (n + columns - 1) // columns
    assert (w, h) == (columns * pw if n >= columns else n * pw, rows * ph), (path, w, h)
    cell, top = (h - 18) // rows, lines * 16 + 2
    out = []
    for k in range(n):
        x0, y0 = (k % columns) * pw, (k // columns) * cell + top
        # The render area only (the label says the time), one pixel in from the separators.
        out.append([px[3 * (y * w + x):3 * (y * w + x) + 3] for y in range(y0, y0 + cell - top - 1) for x in range(x0 + 1, x0 + pw)])
    return out

warm = lambda p: sum(c[0] > c[2] + 40 for c in p)
body = lambda p: sum(min(c) < 235 for c in p)

curl = panels(sys.argv[1], 7)  # t = 0, 0.5, ..., 3
w = [warm(p) for p in curl]
print("  curl: warm pixels per panel", w)
assert w[0] == 0 and w[6] == 0, "torque 0 at 0 s and 3 s: no tint"
assert w[3] == max(w) and w[3] > 100, "the torque peaks at 1.5 s"
assert 0 < w[1] < w[2] < w[3], "the tint grows with the torque"
# t = 1 s and t = 2 s mirror each other (LINEAR keys at 0, 1.5, 3): the same render, up to the last
# bits of the two interpolations (a few silhouette pixels).
off = sum(max(abs(x - y) for x, y in zip(a, b)) > 8 for a, b in zip(curl[2], curl[4]))
assert off < 20, f"t = 1 s and t = 2 s differ in {off} pixels"
moved = sum(a != b for a, b in zip(curl[0], curl[3]))
assert moved > 1000, f"the elbow bends between 0 s and 1.5 s: only {moved} pixels differ"

hold = panels(sys.argv[2], 5)  # t = 0, 0.5, 1, 1.5, 2; STEP keys 0 (min) and 1, 2 (max)
h = [warm(p) for p in hold]
print("  hold: warm pixels per panel", h)
assert h[0] == 0 and h[1] == 0, "STEP holds the minimum until 1 s"
assert h[2] > 5 and hold[2] == hold[3] == hold[4], "STEP holds the maximum from 1 s (the pose does not move; the straight arm bulges little)"
assert hold[0] == hold[1], "no motion in the torque-only clip"

default = panels(sys.argv[3], 8)  # 8 times over [0, 3]
d = [warm(p) for p in default]
assert d[0] == 0 and d[7] == 0 and max(d) > 100, d
print("  default: 8 panels over the clip")
PY

# Bad ranges and clips: refused with the reason, nothing written.
refuse() {
  local want="$1" fragment="$2"; shift 2
  rm -f "$work/bad.png"
  sheet "$@" -o "$work/bad.png" 2>"$work/bad.txt"; local rc=$?
  [ "$rc" = "$want" ] || fail "preview $*: exit $rc, expected $want ($(cat "$work/bad.txt"))"
  grep -qF -- "$fragment" "$work/bad.txt" || fail "preview $*: message lacks '$fragment': $(cat "$work/bad.txt")"
  [ ! -e "$work/bad.png" ] || fail "preview $* wrote a sheet"
}
refuse 2 "needs A:B:STEP" --animation curl --frames 0:3
refuse 2 "needs A:B:STEP" --animation curl --frames a:b:c
refuse 2 "needs A:B:STEP" --animation curl --frames 0:nan:1
refuse 2 "needs A:B:STEP" --animation curl --frames 0:1:2:3
refuse 2 "STEP must be greater than 0" --animation curl --frames 0:3:0
refuse 2 "STEP must be greater than 0" --animation curl --frames 0:3:-1
refuse 2 "B must not be before A" --animation curl --frames 3:0:1
refuse 2 "clip 'curl' runs from 0 s to 3 s" --animation curl --frames 0:10:1
refuse 2 "runs from 0 s to 3 s" --animation curl --frames=-1:3:1
refuse 2 "at most 16" --animation curl --frames 0:3:0.1
refuse 2 "give a step of at least 0.2 s" --animation curl --frames 0:3:0.1
refuse 2 "--torques" --animation curl --torques 10
refuse 2 "--pose" --animation curl --pose "$src/samples/arm/examples/000.glb"
refuse 2 "--channel-heat" --animation curl --channel-heat
refuse 2 "--animation" --frames 0:3:1
"$tsk" -q preview "$work/clip.glb" --animation nosuch -o "$work/bad.png" 2>"$work/bad.txt" && fail "--animation nosuch was accepted"
grep -q "curl" "$work/bad.txt" && grep -q "hold" "$work/bad.txt" || fail "--animation nosuch does not list the clips: $(cat "$work/bad.txt")"
"$tsk" -q preview "$work/clip.glb" --animation 2 -o "$work/bad.png" 2>"$work/bad.txt" && fail "--animation 2 (of 2 clips) was accepted"
python3 "$src/tests/cli/lib/animation_clip.py" strip "$work/arm.glb" "$work/noclips.glb" || fail "stripping the clips"
"$tsk" -q preview "$work/noclips.glb" --animation 0 -o "$work/bad.png" 2>"$work/bad.txt" && fail "--animation on an asset without clips was accepted"
[ ! -e "$work/bad.png" ] || fail "a refused clip wrote a sheet"
echo "preview --animation: contact sheets OK ($work/curl.png)"
