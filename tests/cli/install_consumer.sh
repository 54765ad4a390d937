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
for c in runtime fit lint tools; do
  ls "$prefix"/lib*/libtorqueskin_$c.a >/dev/null || { echo "not installed: libtorqueskin_$c.a"; exit 1; }
done
ls "$prefix"/lib*/cmake/torqueskin/torqueskinConfig.cmake "$prefix"/lib*/cmake/torqueskin/torqueskinConfigVersion.cmake >/dev/null
"$prefix/bin/torqueskin" --help >/dev/null
# The archives define nothing under tinygltf's or stb's own names (an engine may link its own copies).
if command -v nm >/dev/null; then
  clashes=$(nm -C "$prefix"/lib*/libtorqueskin_*.a 2>/dev/null | grep -E ' [TWBDR] ' | grep -E ' (tinygltf::|stbi_|stbiw_|stb_)' || true)
  [[ -z "$clashes" ]] || { echo "the archives export symbols that clash with an engine's own tinygltf/stb:"; head -5 <<<"$clashes"; exit 1; }
fi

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

# The runtime alone, where Ceres cannot be found: one frame of a real fitted asset, which must match
# `torqueskin pose` (the same CPU evaluator) to float32 rounding.
"$cli" -q fit "$src/samples/arm/manifest.json" -o "$scratch/arm.glb"
pose="$src/samples/arm/heldout/000.glb"
"$cli" -q pose "$scratch/arm.glb" --pose "$pose" --torque 25 -o "$scratch/posed.glb"
cmake -S "$src/tests/consumer_runtime" -B "$scratch/runtime_consumer" "${generator[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON >"$scratch/runtime_configure.log" 2>&1 \
  || { cat "$scratch/runtime_configure.log"; echo "find_package(torqueskin COMPONENTS runtime) needs Ceres"; exit 1; }
cmake --build "$scratch/runtime_consumer" -j1 >"$scratch/runtime_build.log" || { cat "$scratch/runtime_build.log"; exit 1; }
"$scratch/runtime_consumer/runtime_consumer" "$scratch/arm.glb" "$pose" 25 "$scratch/frame.f32"
python3 - "$scratch/posed.glb" "$scratch/frame.f32" "$src/tests/cli" <<'PY'
import struct, sys
sys.path.insert(0, sys.argv[3])
import tsk_gltf
posed = tsk_gltf.Asset(sys.argv[1])
expected = []
for prim in posed.json["meshes"][0]["primitives"]:
    expected += posed.read(prim["attributes"]["POSITION"])
data = open(sys.argv[2], "rb").read()
got = struct.unpack(f"<{len(data) // 4}f", data)
if len(got) != len(expected):
    sys.exit(f"runtime consumer wrote {len(got) // 3} vertices, torqueskin pose {len(expected) // 3}")
worst = max(abs(a - b) for a, b in zip(got, expected))
if worst > 1e-6:
    sys.exit(f"runtime consumer differs from torqueskin pose by {worst}")
print(f"runtime consumer: {len(got) // 3} vertices, max |difference| to torqueskin pose {worst:.1e}")
PY
echo ok
