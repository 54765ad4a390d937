// `torqueskin lint`: checks a fitted asset from its bytes up, in order, each stage only trusting
// what the previous one established: the container (glb_container), the JSON text (json_checks),
// buffers and accessors (accessor_data), the core skinning data (core_skin_checks), the extension
// (extension_checks), its numbers (numeric_checks) and, when nothing so far is an error, torqueskin's
// own loaders and a smoke evaluation (smoke_evaluation). Never throws on bad content; every problem is
// a message with a code (lint/codes.h).
#pragma once
#include <string>

#include <torqueskin/version.h>

#include "lint/report.h"

namespace tsk::lint {

inline const std::string kLintVersion = std::string("torqueskin-lint ") + kVersion;

struct LintOptions {
  bool allow_external = true;  // read .bin files beside a .gltf (off for the fuzzer)
};

struct LintOutcome {
  Collector messages;
  std::string mime_type;
  ojson info = ojson::object();  // the validator's `info` plus "TSK_torque_skinning" (the summary)
};

// Throws tsk::Error only when the file cannot be read at all.
LintOutcome lint_file(const std::string& path, const LintOptions& options);

// `name` is used for the file type (.glb) and in messages; `base_dir` resolves relative buffer URIs.
LintOutcome lint_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir, const LintOptions& options);

}  // namespace tsk::lint
