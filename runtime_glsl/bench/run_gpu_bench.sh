#!/usr/bin/env bash
# Per-frame time of the CPU reference, the Vulkan and the OpenGL runtime on the two samples and a
# ≥ 25k-triangle arm, in one run per asset, plus the device time of each pass (Vulkan timestamp
# queries). Without a GPU this measures Mesa lavapipe/llvmpipe (correctness references, not GPU
# speed); on a machine with a GPU set TSK_VULKAN_DEVICE=gpu (the default here) so Vulkan picks it.
#
#   runtime_glsl/bench/run_gpu_bench.sh [BUILD_DIR] [OUT_DIR]
#   TSK_VULKAN_DEVICE=cpu runtime_glsl/bench/run_gpu_bench.sh     # force lavapipe
#   MESA_SHADER_CACHE_DISABLE=true ...                            # reproducible cold starts
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../build}"
out="${2:-$build/gpu_bench}"
cli="$build/bin/torqueskin"
bench="$build/bin/tsk_gpu_bench"
frames="${FRAMES:-100}"
export TSK_VULKAN_DEVICE="${TSK_VULKAN_DEVICE:-gpu}"
[[ -x "$cli" && -x "$bench" ]] || { echo "build torqueskin_cli and tsk_gpu_bench in $build first" >&2; exit 2; }
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) $(uname -n) | $(lscpu | sed -n 's/^Model name: *//p' | head -1) | $(nproc) cores"
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
for spec in "arm::" "leg::" "arm_big:160:80"; do
  IFS=: read -r name rings segments <<<"$spec"
  limb="${name%%_*}"
  if [[ ! -f "$out/$name/manifest.json" ]]; then
    args=()
    [[ -n "$rings" ]] && args+=(--rings "$rings" --segments "$segments")
    "$cli" --quiet synth "$limb" -o "$out/$name" "${args[@]}"
  fi
  [[ -f "$out/$name.glb" ]] || "$cli" --quiet fit "$out/$name/manifest.json" -o "$out/$name.glb"
  "$bench" "$out/$name.glb" --frames "$frames"
done
