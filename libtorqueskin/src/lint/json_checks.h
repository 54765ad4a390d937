// The glTF JSON as text: parsed with nlohmann (syntax errors with line and column), its nesting
// bounded, every number checked to be a finite float32, and typed property access that reports a
// missing or mistyped property with the validator's codes and an RFC 6901 pointer.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "io/gltf_guard.h"
#include "issues/json_props.h"
#include "lint/report.h"

namespace tsk::lint {

// Deeper JSON than this is refused: loaders walk extensions and extras recursively.
inline constexpr int kMaxJsonDepth = kMaxGltfJsonDepth;  // one cap for lint and the loaders

// Parses `text` (found at `file_offset` in the file). Reports INVALID_JSON at the byte offset, with
// line and column, or TYPE_MISMATCH when the root is not an object; returns false then.
bool parse_document(std::string_view text, int64_t file_offset, json& out, Collector& report);

// TSK_NUMBER_NOT_FLOAT32 for every number outside the float32 range (glTF stores float32).
void check_float32_numbers(const json& doc, Collector& report);

}  // namespace tsk::lint
