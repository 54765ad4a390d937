#!/usr/bin/env bash
# `torqueskin pose --backend cpu|vulkan|gl` end to end: the same fitted arm posed by the CPU reference
# and by the GLSL runtime (lavapipe / llvmpipe when there is no GPU) writes the same-sized mesh.
# The numeric parity is tests/unit/gpu_parity_test.cpp; this checks the CLI wiring.
# Args: $1 torqueskin binary, $2 source dir, $3 scratch dir.
set -euo pipefail
cli="$1"; scratch="$3"
rm -rf "$scratch"; mkdir -p "$scratch"
"$cli" --quiet synth arm -o "$scratch/arm"
"$cli" --quiet fit "$scratch/arm/manifest.json" -o "$scratch/arm.glb"
pose="$(ls "$scratch"/arm/examples/*.glb | sed -n 3p)"
"$cli" --quiet pose "$scratch/arm.glb" --pose "$pose" --torque 25 -o "$scratch/cpu.glb" --backend cpu
for backend in vulkan gl; do
  set +e
  "$cli" --quiet pose "$scratch/arm.glb" --pose "$pose" --torque 25 -o "$scratch/$backend.glb" --backend "$backend"
  rc=$?
  set -e
  if [[ $rc -eq 2 ]]; then echo "built without the GLSL runtime: --backend $backend refused as expected"; continue; fi
  [[ $rc -eq 0 ]] || { echo "pose --backend $backend failed ($rc)"; exit 1; }
  [[ "$(stat -c %s "$scratch/cpu.glb")" == "$(stat -c %s "$scratch/$backend.glb")" ]] || { echo "$backend output differs in size from cpu"; exit 1; }
done
if "$cli" --quiet pose "$scratch/arm.glb" --pose "$pose" --torque 25 -o "$scratch/x.glb" --backend metal 2>/dev/null; then
  echo "an unknown backend was accepted"; exit 1
fi
echo ok
