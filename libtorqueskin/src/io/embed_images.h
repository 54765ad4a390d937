// Outputs carry their textures inside: an image that the input references by a relative URI is read
// (inside the input's folder, under the load policy of <torqueskin/load_policy.h>) and stored in the
// output's buffer as a bufferView image with its mimeType. An output written to another folder would
// otherwise need a URI leading out of its own folder, which every torqueskin loader refuses (and a
// viewer given the output alone would miss the texture).
#pragma once
#include "io/asset_document.h"

namespace tsk {

// Embeds every images[i] with a non-data, scheme-less `uri` into doc.bin (new bufferViews at the end).
// `source` names the input in messages. Throws tsk::Error naming the input and /images/i/uri when the
// file is missing or is not a PNG, JPEG, WebP or KTX2 image (and has no mimeType of its own).
void embed_external_images(AssetDocument& doc, const std::string& source);

}  // namespace tsk
