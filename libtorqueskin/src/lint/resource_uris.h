// External resources named by URI, in lint: the folder rule of torqueskin's loaders
// (io/gltf_guard.h resolve_external_uri) reported as findings, so that lint fails exactly the
// references every other command refuses. Khronos's NON_RELATIVE_URI warning is kept as the
// validator gives it; the refusal itself is TSK_URI_OUTSIDE_ASSET.
#pragma once
#include <string>

#include "lint/json_checks.h"

namespace tsk::lint {

// The file a non-data URI at `pointer` names, or "" when it is not followed: absolute or with a
// scheme (NON_RELATIVE_URI; also TSK_URI_OUTSIDE_ASSET unless external URIs are allowed), or leading
// out of `base_dir` through `..` or a symbolic link (TSK_URI_OUTSIDE_ASSET). `on_disk` false checks
// the text only.
std::string resolve_resource_uri(const std::string& uri, const std::string& pointer, const std::string& base_dir, bool on_disk,
                                 Collector& report);

// images[].uri that are not data: URIs, under the same rule (images are never read).
void check_image_uris(const json& doc, const std::string& base_dir, bool on_disk, Collector& report);

}  // namespace tsk::lint
