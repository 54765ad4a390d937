#!/usr/bin/env bash
# The main job on the shipped arm sample: fit the examples into a TSK_torque_skinning asset, then pose
# it on the CPU at one elbow angle and three torques; then compute the torque of the rig's clip
# curl_10kg holding 10 kg (inverse dynamics, written as the clip's torque track) and pose the clip
# at 0, 0.5, ..., 3 s. Prints where the files are.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/dev/setup.sh
out=out/arm
mkdir -p "$out"
tsk=build/bin/torqueskin
"$tsk" fit samples/arm/manifest.json -o "$out/arm_fitted.glb"
pose=samples/arm/heldout/003.glb   # a held-out pose: elbow flexed, not one the fit saw
for torque in 0 20 40; do
  "$tsk" pose "$out/arm_fitted.glb" --pose "$pose" --torque "$torque" -o "$out/arm_posed_${torque}Nm.glb"
done
"$tsk" torque "$out/arm_fitted.glb" --animation curl_10kg --payload 10@wrist -o "$out/arm_curl_10kg.glb"
"$tsk" -q pose "$out/arm_curl_10kg.glb" --animation curl_10kg --frames 0:3:0.5 -o "$out/curl_frames/"
"$tsk" eval samples/arm/manifest.json --heldout samples/arm/heldout.json
echo
echo "fitted asset: $out/arm_fitted.glb"
echo "posed meshes: $out/arm_posed_0Nm.glb $out/arm_posed_20Nm.glb $out/arm_posed_40Nm.glb"
echo "animated:     $out/arm_curl_10kg.glb (curl_10kg with its torque track), posed frames in $out/curl_frames/"
