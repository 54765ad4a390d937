// Where the glTF loaders may look for the bytes of a buffer (and the carried URI of an image).
// By default a URI must be a data: URI or a relative path that, after percent-decoding and symlink
// resolution, stays inside the folder of the file naming it; absolute paths, other schemes (file:,
// http:, ...) and `..` escapes are refused with tsk::Error naming the file and /buffers/N/uri (or
// /images/N/uri: images are never read, but their references obey the same rule).
// Trusted pipelines may lift the folder rule for the whole process (the CLI: --allow-external-uris).
// The other checks (nesting depth, sizes against the bytes present, regular files only) always apply.
#pragma once

namespace tsk {

// Process-wide; thread-safe. Default false.
void set_allow_external_uris(bool allow);
bool allow_external_uris();

}  // namespace tsk
