// The raw errors of the nine cells as CSV (`eval --csv`): fr_degree,fs_degree,example,vertex,sq_error,
// one row per (cell, measured example, glTF vertex), values with 17 significant digits (exact
// round trip). `torqueskin stats` reads it as is (factors: the first two columns; value: the last).
#pragma once
#include <string>
#include <vector>

#include "eval/degree_study.h"

namespace tsk {

// `example` is the 0-based index in the measured manifest; `vertex` the 0-based glTF vertex index
// over the rig mesh's primitives in order (each gets its welded vertex's error). Throws tsk::Error
// naming the file when it cannot be written.
void write_degree_csv(const std::string& path, const DegreeStudy& study, const std::vector<uint32_t>& weld_map);

}  // namespace tsk
