#!/usr/bin/env bash
# Installs what torqueskin needs on Debian 12 (as root), then configures and builds it into ./build.
# Idempotent: packages already present are not reinstalled; the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/../.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git python3 python3-venv nodejs npm
  libtinygltf-dev libdraco-dev draco libeigen3-dev libceres-dev libsuitesparse-dev
  libgtest-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libtbb-dev libstb-dev
  glslc glslang-tools spirv-tools mesa-vulkan-drivers libvulkan-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libembree-dev libopenimageio-dev openimageio-tools
  libmeshoptimizer-dev
)
missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" == *"install ok installed"* ]] || missing+=("$p")
done
# node/npm may come from elsewhere (e.g. a preinstalled Node): accept working commands.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
read -r -a missing <<< "${missing[*]}"
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
