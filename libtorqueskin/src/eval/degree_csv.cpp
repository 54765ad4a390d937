#include "eval/degree_csv.h"

#include <torqueskin/output_safety.h>
#include <torqueskin/types.h>

#include <cmath>
#include <cstdio>

#include "io/output_file.h"

namespace tsk {

void write_degree_csv(const std::string& path, const DegreeStudy& study, const std::vector<uint32_t>& weld_map) {
  std::string csv = "fr_degree,fs_degree,example,vertex,sq_error\n";
  char line[96];
  size_t line_number = 1;  // the header
  for (const DegreeCell& c : study.cells)
    for (size_t r = 0; r < c.squared.size(); ++r)
      for (size_t v = 0; v < weld_map.size(); ++v) {
        const double e = c.squared[r][weld_map[v]];
        ++line_number;
        // A NaN would reach stats and spreadsheets as text "nan": refused before any byte is written.
        if (!std::isfinite(e))
          throw Error(non_finite_output_message(
              path,
              "line " + std::to_string(line_number) + " (fr_degree " + std::to_string(c.fr) + ", fs_degree " + std::to_string(c.fs) +
                  ", example " + std::to_string(study.example[r]) + ", vertex " + std::to_string(v) + "), column sq_error",
              e, "the fit of that cell gave no finite position there; check the manifest's examples with `torqueskin inspect`"));
        std::snprintf(line, sizeof line, "%d,%d,%zu,%zu,%.17g\n", c.fr, c.fs, study.example[r], v, e);
        csv += line;
      }
  write_file_atomic(path, csv);  // atomic, checked against the inputs (io/output_file.h)
}

namespace {

// A CSV field: quoted (quotes doubled) when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void write_channel_degree_csv(const std::string& path, const ChannelDegreeStudy& study, const std::vector<uint32_t>& weld_map) {
  std::string csv = "channel,fr_degree,fs_degree,example,vertex,sq_error\n";
  char line[96];
  size_t line_number = 1;  // the header
  for (const std::vector<ChannelDegreeCells>* list : {&study.channels, &study.groups})
    for (const ChannelDegreeCells& ch : *list) {
      const std::string name = csv_field(ch.name) + ",";
      for (const DegreeCell& c : ch.cells)
        for (size_t r = 0; r < c.squared.size(); ++r)
          for (const uint32_t v : ch.region) {  // the channel's region only (docs/eval.md)
            const double e = c.squared[r][weld_map.at(v)];
            ++line_number;
            if (!std::isfinite(e))
              throw Error(non_finite_output_message(
                  path,
                  "line " + std::to_string(line_number) + " (channel " + ch.name + ", fr_degree " + std::to_string(c.fr) + ", fs_degree " +
                      std::to_string(c.fs) + ", example " + std::to_string(study.example[r]) + ", vertex " + std::to_string(v) +
                      "), column sq_error",
                  e, "the fit of that cell gave no finite position there; check the manifest's examples with `torqueskin inspect`"));
            std::snprintf(line, sizeof line, "%d,%d,%zu,%zu,%.17g\n", c.fr, c.fs, study.example[r], static_cast<size_t>(v), e);
            csv += name;
            csv += line;
          }
    }
  write_file_atomic(path, csv);  // atomic, checked against the inputs (io/output_file.h)
}

}  // namespace tsk
