#include "eval/degree_csv.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace tsk {

void write_degree_csv(const std::string& path, const DegreeStudy& study, const std::vector<uint32_t>& weld_map) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw Error(path + ": cannot write the CSV (" + std::strerror(errno) + ")");
  std::fputs("fr_degree,fs_degree,example,vertex,sq_error\n", f.get());
  for (const DegreeCell& c : study.cells)
    for (size_t r = 0; r < c.squared.size(); ++r)
      for (size_t v = 0; v < weld_map.size(); ++v)
        std::fprintf(f.get(), "%d,%d,%zu,%zu,%.17g\n", c.fr, c.fs, study.example[r], v, c.squared[r][weld_map[v]]);
  if (std::fflush(f.get()) != 0 || std::ferror(f.get())) throw Error(path + ": writing the CSV failed (" + std::strerror(errno) + ")");
}

}  // namespace tsk
