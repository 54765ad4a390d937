// `torqueskin stats`: two-way ANOVA with interaction (Type III SS) and Scheffé post hoc tests on a CSV
// of samples, reported as the paper's tables (text) or as JSON with full-precision numbers.
#include <torqueskin/stats.h>
#include <torqueskin/types.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "exit_status.h"
#include "log.h"
#include "stats_report.h"

namespace tsk::cli {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_stats(const GlobalArgs& global, const StatsArgs& args) {
  stats::ColumnChoice choice;
  choice.value = args.value;
  if (!args.factors.empty()) {
    const std::size_t comma = args.factors.find(',');
    const auto trimmed = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t") + 1);
      return s;
    };
    if (comma != std::string::npos) {
      choice.factor_a = trimmed(args.factors.substr(0, comma));
      choice.factor_b = trimmed(args.factors.substr(comma + 1));
    }
    if (comma == std::string::npos || choice.factor_a.empty() || choice.factor_b.empty() || choice.factor_b.find(',') != std::string::npos)
      return report_error(args.csv + ": --factors must name exactly two columns, as A,B (got '" + args.factors + "')", 2);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<stats::ChannelSamples> layouts;
  try {
    layouts = stats::read_channel_two_way_csv(args.csv, choice);
  } catch (const Error& e) {
    // The reader's messages start with the file name. A file it cannot open or that is not a regular
    // file (a FIFO, a device: refused, never opened) means the command could not run (exit 2), unlike
    // a file with bad content (exit 1): report_failure tells them apart.
    return report_failure(e);
  }
  const double t_read = seconds_since(t0);

  // One layout per channel of eval's several-channel CSV; one unnamed layout for any other file.
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<StatsReport> reports;
  std::size_t rows = 0;
  for (const stats::ChannelSamples& layout : layouts) {
    const stats::TwoWaySamples& samples = layout.samples;
    rows += samples.value.size();
    try {
      reports.push_back(analyse_two_way(args.csv, samples.value_name,
                                        stats::cell_statistics({samples.a.name, samples.a.levels}, {samples.b.name, samples.b.levels},
                                                               samples.a.index, samples.b.index, samples.value),
                                        args.alpha));
    } catch (const Error& e) {
      return report_error(args.csv + ": " + (layout.channel.empty() ? "" : "channel '" + layout.channel + "': ") + e.what(), 1);
    }
  }
  if (global.verbose)
    log_line(global, "read " + std::to_string(rows) + " rows in " + format("%.3f", t_read) + " s, analysis in " +
                         format("%.3f", seconds_since(t1)) + " s");

  std::string out;
  if (layouts.size() == 1 && layouts.front().channel.empty()) {
    out = args.format == "json" ? json_report(reports.front()) : text_report(reports.front());
  } else if (args.format == "json") {
    nlohmann::ordered_json j;
    j["file"] = args.csv;
    j["channels"] = nlohmann::ordered_json::array();
    for (std::size_t c = 0; c < layouts.size(); ++c)
      j["channels"].push_back({{"channel", layouts[c].channel}, {"analysis", nlohmann::ordered_json::parse(json_report(reports[c]))}});
    out = j.dump(2) + "\n";
  } else {
    for (std::size_t c = 0; c < layouts.size(); ++c)
      out += std::string(c ? "\n" : "") + "== channel '" + layouts[c].channel + "' (" + std::to_string(layouts[c].samples.value.size()) +
             " rows) ==\n\n" + text_report(reports[c]);
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
  return finish_stdout(0);
}

}  // namespace tsk::cli
