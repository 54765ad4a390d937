#!/usr/bin/env bash
# Installs, builds and runs the whole test suite (unit tests, CLI tests, cross-checks against the
# Khronos glTF-Validator, JSON Schema and statsmodels). Exits non-zero when a test fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/dev/setup.sh
# Blender for tests/cli/blender_roundtrip.sh (the add-on in tools/blender); Debian's blender does not pull in
# python3-numpy, which its glTF add-on needs. Installed here, so that test must run: TSK_REQUIRE_BLENDER=1.
for p in blender python3-numpy; do
  [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" == *"install ok installed"* ]] ||
    { echo "test: installing blender python3-numpy" >&2; apt-get update -qq; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq blender python3-numpy >/dev/null; break; }
done
export TSK_REQUIRE_BLENDER=1
# The cross-check tools, prepared once here so parallel tests do not race to create them.
if [ ! -x build/tests/pyvenv/bin/python ]; then
  python3 -m venv build/tests/pyvenv
fi
build/tests/pyvenv/bin/python -c "import jsonschema, numpy, scipy, statsmodels, pandas" 2>/dev/null ||
  build/tests/pyvenv/bin/pip install -q jsonschema numpy scipy statsmodels pandas
if [ ! -d build/tests/npm/node_modules/gltf-validator ]; then
  mkdir -p build/tests/npm
  npm install --prefix build/tests/npm --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10
fi
# glTF-Transform's CLI and gltfpack, pinned, for tests/cli/gltf_transform_pipeline.sh (with the plugin in
# tools/gltf-transform/), meshopt_input.sh and reattach.sh.
if [ "$(node -p "try { require('./build/tests/npm/node_modules/@gltf-transform/cli/package.json').version } catch (e) { '' }")" != 4.5.1 ] ||
  [ ! -d build/tests/npm/node_modules/gltfpack ]; then
  npm install --prefix build/tests/npm --no-audit --no-fund --silent --save-exact @gltf-transform/cli@4.5.1 gltf-validator@2.0.0-dev.3.10 gltfpack@1.3.0
fi
ctest --test-dir build --output-on-failure -j 2
