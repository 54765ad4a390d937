// libFuzzer target for inspect's entry: any bytes as a .glb (GLB magic) or .gltf, written to a
// private file in the temporary folder (inspect reads a path) and inspected, then rendered as JSON.
// tsk::Error is the expected answer to bad input; anything else is a finding.
#include <torqueskin/inspect.h>
#include <torqueskin/types.h>

#include <unistd.h>

#include <cstring>
#include <exception>
#include <filesystem>

#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (size_t(1) << 22)) return 0;
  static const std::string stem = (std::filesystem::temp_directory_path() / ("tsk_inspect_fuzz_" + std::to_string(::getpid()))).string();
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = stem + (glb ? ".glb" : ".gltf");
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const tsk::AssetInspection a = tsk::inspect_asset(path);
    if (tsk::inspection_to_json(a).empty()) __builtin_trap();  // an inspection must always render
  } catch (const tsk::Error&) {
    // a clear error: the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inspect_fuzzer: raw library exception reached the caller: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
