#!/usr/bin/env bash
# Golden images of `torqueskin preview` (tests/golden/*.png, 256x128, built-in font): the renders
# must match within a tolerance that absorbs compiler/Embree differences at silhouettes (idiff: at
# most 0.3% of the pixels may differ by more than 0.1), and a wrong torque must not pass.
# Regenerate after an intended change: TSK_UPDATE_GOLDEN=1 ctest -R cli_preview_golden.
set -uo pipefail
tsk="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
if [ ! -x "$(dirname "$tsk")/torqueskin-preview" ]; then echo "SKIP: torqueskin-preview not built (TSK_BUILD_RENDER=OFF)"; exit 0; fi
command -v idiff >/dev/null || { echo "SKIP: idiff (openimageio-tools) not installed"; exit 0; }
golden="$src/tests/golden"
tol=(-fail 0.1 -failpercent 0.3)

"$tsk" -q fit "$src/samples/leg/manifest.json" -o "$work/leg.glb" || fail "fit"
common=(--width 256 --height 128 --builtin-font -q)
sheet() { "$tsk" preview "$work/leg.glb" --pose "$src/samples/leg/heldout/008.glb" --tint-scale 4 "${common[@]}" "$@"; }
sheet --torques 0,120 -o "$work/torques.png" || fail "preview at 0,120"
sheet --torques 0,60 -o "$work/wrong_torque.png" || fail "preview at 0,60"
"$tsk" preview "$work/leg.glb" --error-against "$src/samples/leg/examples/029.glb" "${common[@]}" -o "$work/error.png" || fail "preview --error-against"
"$tsk" preview "$work/leg.glb" --torques 0,120 "${common[@]}" -o "$work/sheet.exr" || fail "EXR output"
[ -s "$work/sheet.exr" ] || fail "no EXR written"

if [ "${TSK_UPDATE_GOLDEN:-0}" = 1 ]; then
  cp "$work/torques.png" "$golden/preview_leg_torques.png"
  cp "$work/error.png" "$golden/preview_leg_error.png"
  echo "updated the golden images"; exit 0
fi
for name in torques error; do
  idiff "${tol[@]}" "$golden/preview_leg_$name.png" "$work/$name.png" > "$work/idiff_$name.txt"; rc=$?
  [ "$rc" -le 1 ] || { cat "$work/idiff_$name.txt" >&2; fail "$name.png differs from tests/golden/preview_leg_$name.png"; }
done
idiff "${tol[@]}" "$golden/preview_leg_torques.png" "$work/wrong_torque.png" > "$work/idiff_wrong.txt"; rc=$?
[ "$rc" -ge 2 ] || { cat "$work/idiff_wrong.txt" >&2; fail "a sheet at the wrong torque (60 instead of 120) passed the golden comparison"; }
# The CLI without the render library must start without OpenImageIO.
if command -v ldd >/dev/null; then grep -qi openimageio <<< "$(ldd "$tsk")" && fail "the torqueskin binary links OpenImageIO"; fi
echo "preview golden images OK"
