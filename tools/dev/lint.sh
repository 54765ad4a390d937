#!/usr/bin/env bash
# Style and static checks (CI runs this after the tests; .ci/run): clang-format over every C++ file
# of the tree (.clang-format) and clang-tidy over the library, the CLI and the GPU plumbing
# (.clang-tidy, with the compile commands of ./build). Debian's clang-format / clang-tidy 14.
# Exits non-zero on a finding. `tools/dev/lint.sh --fix` rewrites the files clang-format would change.
set -euo pipefail
cd "$(dirname "$0")/../.."
missing=()
command -v clang-format >/dev/null || missing+=(clang-format)
command -v run-clang-tidy >/dev/null || missing+=(clang-tidy)
if [ "${#missing[@]}" -gt 0 ]; then
  echo "lint: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}" >/dev/null
fi
mapfile -t sources < <(git ls-files '*.cpp' '*.h')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${sources[@]}"
  exit 0
fi
echo "lint: clang-format on ${#sources[@]} files" >&2
clang-format --dry-run --Werror "${sources[@]}"
[ -f build/compile_commands.json ] || bash tools/dev/setup.sh
echo "lint: clang-tidy (checks in .clang-tidy)" >&2
# Only the project's own translation units: the library, the render library, the CLI, the GPU plumbing.
run-clang-tidy -p build -j "$(nproc)" -quiet '(libtorqueskin/src|libtorqueskin/render|tools/torqueskin|runtime_glsl/gpu)/.*\.cpp$' \
  > build/clang-tidy.log 2>&1 || { grep -E '(error|warning): ' build/clang-tidy.log | sort -u; echo "lint: clang-tidy found problems (build/clang-tidy.log)"; exit 1; }
echo "lint: clean"
