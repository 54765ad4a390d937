// How the library writes its outputs, so that no command loses or corrupts a file:
// - every file a loader reads (manifests, glTF files, their buffers and images, pose files, models)
//   is remembered by identity (device + inode, after symlinks), and an output whose path resolves to
//   one of them is refused with tsk::FileError before anything is written;
// - a regular-file output is written to a temporary file in its own folder and renamed over the
//   target, so a reader sees the old file or the new one, never a part; a write error (disk full)
//   removes the temporary and throws tsk::FileError naming the output;
// - an output that exists and is not a regular file (/dev/stdout, /dev/full, a FIFO) is written
//   directly, never renamed over, and its write errors are reported the same way;
// - the temporaries are registered, and install_temp_file_cleanup() removes them on SIGINT/SIGTERM.
#pragma once
#include <string>
#include <vector>

namespace tsk {

// Remembers `path` (a file this process reads) as an input: no output may replace it. Missing paths
// are ignored. Thread-safe; the loaders call it for every file they read.
void remember_input_file(const std::string& path);

// Throws tsk::FileError "PATH: is the input FILE ...; choose another output path" when `path`
// resolves to a remembered input (same file through a symlink, a hard link or `..`).
void check_not_an_input(const std::string& path);

// check_not_an_input for `path` and, for a .gltf, the STEM.bin a fresh output writes beside it.
void check_output_against_inputs(const std::string& path);

// Throws tsk::FileError "A and B are the same file ...; choose distinct output paths" when two of the
// outputs one command writes are one file (through a symlink, a hard link or `..`): the second would
// replace the first. A path that does not exist yet is compared after resolving its folder's links.
void check_distinct_outputs(const std::vector<std::string>& paths);

// The message for a number that is not finite (NaN, infinite) about to be written to `output`:
// "OUTPUT: not written: WHERE is NaN (not a finite number); WHAT_TO_DO". `where` names the row and
// column (or vertex). Callers test std::isfinite and throw it as tsk::Error (exit 1: an input led to
// it) before writing anything.
std::string non_finite_output_message(const std::string& output, const std::string& where, double value, const std::string& what_to_do);

// Remembers a .gltf/.glb and the files its buffer and image URIs name (resolved in its folder) as
// inputs, for readers that do not go through the loaders (lint). Unreadable parts are skipped.
void remember_gltf_inputs(const std::string& path);

// Checks an output path before any work: not empty, not a folder, its folder exists, and (when
// `extensions` is not empty) it ends in one of them (".glb", ".gltf"; case-insensitive). `option`
// names the option in the message ("-o"). Throws tsk::FileError.
void check_output_path(const std::string& path, const std::string& option, const std::vector<std::string>& extensions = {});

// Writes `bytes` to `path` as described above. Throws tsk::FileError naming `path`.
void write_output_file(const std::string& path, const std::string& bytes);

// A temporary beside `path` for a writer that needs a file name (an image library): registered for
// signal cleanup until publish_temp_file renames it over `path` (after the input check) or
// discard_temp_file removes it.
std::string make_temp_file_path(const std::string& path);
void publish_temp_file(const std::string& temp_path, const std::string& path);
void discard_temp_file(const std::string& temp_path);

// Removes the registered temporaries when SIGINT or SIGTERM arrives, then dies of the signal as
// before. Call once at start-up.
void install_temp_file_cleanup();

}  // namespace tsk
