#include "io/embed_images.h"

#include <torqueskin/types.h>

#include "io/gltf_guard.h"

namespace tsk {

namespace {

// The image type from its first bytes: the formats glTF and its texture extensions name.
std::string sniff_mime_type(const std::string& bytes) {
  auto starts = [&](const char* magic, size_t n, size_t at = 0) { return bytes.size() >= at + n && bytes.compare(at, n, magic, n) == 0; };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "image/png";
  if (starts("\xff\xd8\xff", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xabKTX 20\xbb\r\n\x1a\n", 12)) return "image/ktx2";
  return {};
}

}  // namespace

void embed_external_images(AssetDocument& doc, const std::string& source) {
  if (!doc.json.contains("images") || !doc.json["images"].is_array()) return;
  ojson& images = doc.json["images"];
  for (size_t i = 0; i < images.size(); ++i) {
    ojson& image = images[i];
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0 || uri_is_non_relative(uri)) continue;  // kept as written
    const std::string where = source + ": /images/" + std::to_string(i) + "/uri";
    const std::string path = resolve_external_uri(uri, doc.source_dir, where, true);
    const std::string bytes =
        read_regular_file(path, where + ": the image '" + uri + "' is missing; put it beside the asset, or remove the image from it");
    std::string mime = image.contains("mimeType") && image["mimeType"].is_string() ? image["mimeType"].get<std::string>() : "";
    if (mime.empty()) mime = sniff_mime_type(bytes);
    if (mime.empty())
      throw Error(where + ": '" + uri + "' is not a PNG, JPEG, WebP or KTX2 image and has no mimeType; give the image its mimeType");
    while (doc.bin.size() % 4 != 0) doc.bin.push_back(0);
    if (!doc.json.contains("bufferViews")) doc.json["bufferViews"] = ojson::array();
    doc.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", doc.bin.size()}, {"byteLength", bytes.size()}});
    doc.bin.insert(doc.bin.end(), bytes.begin(), bytes.end());
    image.erase("uri");
    image["bufferView"] = doc.json["bufferViews"].size() - 1;
    image["mimeType"] = mime;
  }
}

}  // namespace tsk
