#include "lint/resource_uris.h"

#include <torqueskin/types.h>
#include <torqueskin/load_policy.h>

#include <cctype>

namespace tsk::lint {

std::string resolve_resource_uri(const std::string& uri, const std::string& pointer, const std::string& base_dir, bool on_disk,
                                 Collector& report) {
  if (uri_is_non_relative(uri)) {
    report.add("NON_RELATIVE_URI", pointer, "Non-relative URI found: " + uri + " (not followed).");
    if (allow_external_uris()) return {};
  }
  // resolve_external_uri's message starts with `where`; a marker that is cut off again.
  static const std::string kWhere = "@";
  try {
    return resolve_external_uri(uri, base_dir, kWhere, on_disk);
  } catch (const Error& e) {
    std::string why = e.what();
    if (why.rfind(kWhere + ": ", 0) == 0) why.erase(0, kWhere.size() + 2);
    if (!why.empty()) why[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(why[0])));
    report.add("TSK_URI_OUTSIDE_ASSET", pointer, why + ".");
    return {};
  }
}

void check_image_uris(const json& doc, const std::string& base_dir, bool on_disk, Collector& report) {
  const auto images = doc.find("images");
  if (images == doc.end() || !images->is_array()) return;  // the schema checks report it
  for (size_t i = 0; i < images->size(); ++i) {
    const json& image = (*images)[i];
    if (!image.is_object()) continue;
    const auto uri = image.find("uri");
    if (uri == image.end() || !uri->is_string() || uri->get<std::string>().rfind("data:", 0) == 0) continue;
    resolve_resource_uri(uri->get<std::string>(), pointer_join(pointer_join("/images", i), "uri"), base_dir, on_disk, report);
  }
}

}  // namespace tsk::lint
