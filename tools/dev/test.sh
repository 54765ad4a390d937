#!/usr/bin/env bash
# Installs, builds and runs the whole test suite (unit tests, CLI tests, cross-checks against the
# Khronos glTF-Validator, JSON Schema and statsmodels). Exits non-zero when a test fails.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/dev/setup.sh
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
# The meshopt encoders tests/cli/meshopt_input.sh makes its inputs with.
if [ ! -d build/tests/npm/node_modules/gltfpack ] || [ ! -d build/tests/npm/node_modules/@gltf-transform/cli ]; then
  npm install --prefix build/tests/npm --no-audit --no-fund --silent gltfpack@1.3.0 @gltf-transform/cli@4.5.1
fi
ctest --test-dir build --output-on-failure -j 2
