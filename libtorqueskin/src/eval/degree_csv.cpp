#include "eval/degree_csv.h"

#include <cstdio>

#include "io/output_file.h"

namespace tsk {

void write_degree_csv(const std::string& path, const DegreeStudy& study, const std::vector<uint32_t>& weld_map) {
  std::string csv = "fr_degree,fs_degree,example,vertex,sq_error\n";
  char line[96];
  for (const DegreeCell& c : study.cells)
    for (size_t r = 0; r < c.squared.size(); ++r)
      for (size_t v = 0; v < weld_map.size(); ++v) {
        std::snprintf(line, sizeof line, "%d,%d,%zu,%zu,%.17g\n", c.fr, c.fs, study.example[r], v, c.squared[r][weld_map[v]]);
        csv += line;
      }
  write_file_atomic(path, csv);  // atomic, checked against the inputs (io/output_file.h)
}

}  // namespace tsk
