#!/usr/bin/env bash
# The CLI uses libtorqueskin through its public headers only: every file under tools/ may include
# (quoted) only files of tools/ itself or public <torqueskin/...> headers, and nothing of
# libtorqueskin/src (quoted or angled, e.g. "fit/example_set.h" or <io/gltf_load.h>) nor tinygltf.
# Also: no public header names tinygltf, nlohmann or stb (their types stay inside the archive).
# Usage: check_public_includes.sh TORQUESKIN_BINARY SOURCE_DIR [SCRATCH]  (the binary is not used)
set -euo pipefail
src=${2:?source dir}
pub="$src/libtorqueskin/include"
priv="$src/libtorqueskin/src"
fail=0
while IFS= read -r -d '' f; do
  dir=$(dirname "$f")
  while IFS= read -r line; do
    kind=${line:0:1}
    name=${line:1:${#line}-2}
    bad=""
    if [[ $kind == '"' ]]; then
      if [[ -f "$dir/$name" ]]; then
        case "$(realpath -m "$dir/$name")" in "$(realpath -m "$src/tools")"/*) ;; *) bad="outside tools/";; esac
      elif [[ $name == torqueskin/* && -f "$pub/$name" ]]; then :
      else bad="not a header of tools/ or a public torqueskin/ header"; fi
    else
      if [[ $name == torqueskin/* ]]; then
        # torqueskin/version.h is generated (cmake/version.h.in); runtime_glsl/ holds the GPU layout header.
        [[ -f "$pub/$name" || $name == torqueskin/runtime_glsl/* || $name == torqueskin/version.h ]] || bad="no such public header"
      elif [[ -f "$priv/$name" || $name == src/* ]]; then bad="a private libtorqueskin/src header"
      elif [[ $name == tiny_gltf.h || $name == stb_*.h ]]; then bad="third-party code compiled into libtorqueskin"
      fi
    fi
    if [[ -n $bad ]]; then
      echo "${f#$src/}: #include ${line}: $bad" >&2
      fail=1
    fi
  done < <(sed -nE 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*(["<][^">]+[">]).*/\1/p' "$f")
done < <(find "$src/tools" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.hpp' -o -name '*.cc' \) -print0)
if grep -rnE '#[[:space:]]*include[[:space:]]*[<"](tiny_gltf|nlohmann/|stb_)|tinygltf::|nlohmann::' "$pub/torqueskin" >&2; then
  echo "public headers must not name third-party types (above)" >&2
  fail=1
fi
if [[ $fail -ne 0 ]]; then
  echo "check_public_includes: FAILED (the CLI must use only <torqueskin/...> public headers)" >&2
  exit 1
fi
echo "check_public_includes: ok"
