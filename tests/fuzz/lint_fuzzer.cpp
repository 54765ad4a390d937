// libFuzzer target: any bytes, read as a .glb when they start with the GLB magic and as a .gltf
// otherwise, through the whole lint (container, JSON, accessors, skin, extension, factor, and — when
// the raw checks pass — torqueskin's own loaders and the smoke evaluation), then both renderings of
// the report. External files are never opened. Build and run: docs/lint-codes.md "Fuzzing".
#include <cstdint>
#include <cstring>
#include <string>

#include "lint/lint.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (size_t(1) << 24)) return 0;  // larger inputs only slow the search down
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const tsk::lint::LintOutcome outcome = tsk::lint::lint_bytes(bytes, glb ? "fuzz.glb" : "fuzz.gltf", "", tsk::lint::LintOptions{false});
  const tsk::lint::FileReport report =
      tsk::lint::make_report("fuzz", outcome.mime_type, outcome.messages, tsk::lint::ReportOptions{}, outcome.info);
  const std::string json = tsk::lint::to_khronos_json(report, "fuzz").dump(-1, ' ', false, tsk::lint::ojson::error_handler_t::replace);
  const std::string text = tsk::lint::to_text_lines(report);
  if (json.empty() || (text.empty() && !report.messages.empty())) __builtin_trap();  // a report must always render
  return 0;
}
