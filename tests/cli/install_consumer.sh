#!/usr/bin/env bash
# `cmake --install` into a scratch prefix, then an integrator's project (tests/consumer/) configured
# with find_package(torqueskin) against that prefix, built and run. Checks the installed layout too.
# Args: $1 torqueskin binary (in <build>/bin/), $2 source dir, $3 scratch dir.
set -euo pipefail
cli="$1"; src="$2"; scratch="$3"
build="$(cd "$(dirname "$cli")/.." && pwd)"
prefix="$scratch/prefix"
rm -rf "$scratch"; mkdir -p "$scratch"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log"

expected=(bin/torqueskin include/torqueskin/model.h include/torqueskin/types.h)
# The GLSL runtime's files exist where it was built (runtime_glsl/spv in the build tree).
[[ -d "$build/runtime_glsl/spv" ]] && expected+=(include/torqueskin/runtime_glsl/tsk_layout.h share/torqueskin/shaders/skin.comp \
  share/torqueskin/shaders/spirv/skin.spv share/torqueskin/shaders/spirv/skin.gl.spv)
for f in "${expected[@]}"; do
  [[ -f "$prefix/$f" ]] || { echo "not installed: $f"; exit 1; }
done
ls "$prefix"/lib*/libtorqueskin.a >/dev/null || { echo "not installed: libtorqueskin.a"; exit 1; }
ls "$prefix"/lib*/cmake/torqueskin/torqueskinConfig.cmake "$prefix"/lib*/cmake/torqueskin/torqueskinConfigVersion.cmake >/dev/null
"$prefix/bin/torqueskin" --help >/dev/null

# Nothing from the build or source tree may leak into the package (paths must be relocatable).
if grep -rl -e "$build" -e "$src/libtorqueskin" "$prefix"/lib*/cmake/torqueskin; then
  echo "the installed package refers to the build or source tree"; exit 1
fi

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$src/tests/consumer" -B "$scratch/consumer" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$scratch/configure.log" \
  || { cat "$scratch/configure.log"; exit 1; }
grep -qx "torqueskin_DIR:PATH=$prefix/lib[^/]*/cmake/torqueskin" "$scratch/consumer/CMakeCache.txt" \
  || { echo "the consumer did not find the package in $prefix"; exit 1; }
cmake --build "$scratch/consumer" -j1 >"$scratch/build.log" || { cat "$scratch/build.log"; exit 1; }
"$scratch/consumer/consumer"
echo ok
