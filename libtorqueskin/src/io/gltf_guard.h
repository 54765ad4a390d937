// The hardened entry every glTF loader passes before tinygltf (or any JSON parser) sees a file:
// load_gltf, load_gltf_from_memory and load_asset_document all call check_gltf_bytes on the bytes
// they read through read_regular_file. It refuses, with tsk::Error "FILE: /json/pointer: what; what
// to do": JSON nested deeper than kMaxGltfJsonDepth; a GLB container, buffer, bufferView, accessor
// (sparse parts included) or KHR_draco_mesh_compression.bufferView that claims more bytes than exist;
// files that are not regular files; and external URIs outside the referencing file's folder (unless
// <torqueskin/load_policy.h> allows them). Nothing is allocated from a size the file claims.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

namespace tsk {

inline constexpr int kMaxGltfJsonDepth = 64;  // lint's kMaxJsonDepth too

// Maximum nesting of arrays/objects outside strings in JSON text, and in `deepest_at` the offset
// where kMaxGltfJsonDepth is first exceeded (0 when it is not). No recursion: safe on any text.
int json_nesting_depth(const char* text, size_t size, size_t& deepest_at);

// The whole of a local file. Only regular files are opened (a FIFO, device or directory is an error
// naming `path`, never a blocking open); the size is known before reading. A missing file throws
// `missing_message` when given, else "PATH: file not found".
std::string read_regular_file(const std::string& path, const std::string& missing_message = {});

// Where the bytes of external resources come from, for check_gltf_bytes.
struct GuardSource {
  bool on_disk = true;  // resolve symlinks and stat files; false: a caller's reader (paths stay lexical)
  // Size of the resource at a resolved path; returns false when it does not exist (tinygltf then
  // reports it). Throws for a resource that exists but cannot be read as a regular file.
  std::function<bool(const std::string& path, uint64_t& size)> size_of;
};

// Resolves a non-data URI of `where` (e.g. "FILE: /buffers/0/uri") against `base_dir` under the load
// policy: percent-decoded, relative, no scheme, inside base_dir after resolving symlinks (on disk).
// Returns the joined path.
std::string resolve_external_uri(const std::string& uri, const std::string& base_dir, const std::string& where, bool on_disk);

// Whether a URI is absolute or has a scheme (file:, http:, C:...), before percent-decoding: what
// the validator calls NON_RELATIVE_URI.
bool uri_is_non_relative(const std::string& uri);

// Disk sizes: stat, regular files only.
GuardSource disk_guard_source();

// Checks the bytes of a .gltf/.glb named `name` whose external URIs are relative to `base_dir`.
void check_gltf_bytes(const std::string& bytes, const std::string& name, const std::string& base_dir, const GuardSource& source);

}  // namespace tsk
