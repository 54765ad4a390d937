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
  stats::TwoWaySamples samples;
  try {
    samples = stats::read_two_way_csv(args.csv, choice);
  } catch (const Error& e) {
    // The reader's messages start with the file name. A file it cannot open or that is not a regular
    // file (a FIFO, a device: refused, never opened) means the command could not run (exit 2), unlike
    // a file with bad content (exit 1): report_failure tells them apart.
    return report_failure(e);
  }
  const double t_read = seconds_since(t0);

  StatsReport r;
  const auto t1 = std::chrono::steady_clock::now();
  try {
    r = analyse_two_way(args.csv, samples.value_name,
                        stats::cell_statistics({samples.a.name, samples.a.levels}, {samples.b.name, samples.b.levels}, samples.a.index,
                                               samples.b.index, samples.value),
                        args.alpha);
  } catch (const Error& e) {
    return report_error(args.csv + ": " + e.what(), 1);
  }
  if (global.verbose)
    log_line(global, "read " + std::to_string(samples.value.size()) + " rows in " + format("%.3f", t_read) + " s, analysis in " +
                         format("%.3f", seconds_since(t1)) + " s");

  const std::string out = args.format == "json" ? json_report(r) : text_report(r);
  std::fwrite(out.data(), 1, out.size(), stdout);
  return finish_stdout(0);
}

}  // namespace tsk::cli
