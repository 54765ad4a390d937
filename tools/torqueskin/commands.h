// The subcommands of the `torqueskin` CLI. main.cpp owns the argument parsing (CLI11 lives in that one
// translation unit); each cmd_*.cpp implements one run_* function as a thin shell over the library.
// Each returns the process exit code: 0 success, 1 problems found / bad input, 2 could not run.
#pragma once
#include <string>
#include <vector>

namespace tsk::cli {

struct GlobalArgs {
  bool quiet = false;    // no progress on stderr
  bool verbose = false;  // per-stage timings on stderr
};

struct FitArgs {
  std::string manifest;
  std::string output;
  std::string fr_degree = "2";  // 1..3 or "auto"
  std::string fs_degree = "2";
  std::string formulation = "lbs-relative";  // or "paper"
  double anchor_threshold = 0.01;
  double ridge = 1e-2;
  int threads = 0;  // 0 = all cores
};

struct PoseArgs {
  std::string model;
  std::string pose;
  double torque = 0.0;
  std::string output;
  std::string backend = "cpu";
};

struct BenchArgs {
  std::string model;
  int frames = 200;
  std::string format = "text";
};

struct SynthArgs {
  std::string what;  // "arm" or "leg"
  std::string output_dir;
  int rings = 0;     // 0 = the shipped sample's resolution
  int segments = 0;
  int angles = 0;    // 0 = default
  int torques = 0;   // per angle, including min and max; 0 = default
};

struct StatsArgs {
  std::string csv;
  std::string factors;  // "A,B" column names; empty = first two columns
  std::string value;    // column name; empty = last column
  std::string format = "text";
  double alpha = 0.05;
};

struct EvalArgs {
  std::string manifest;
  std::string heldout;               // a second manifest of examples kept out of the fit
  std::string protocol = "in-sample";  // in-sample | loo | kfold=K (ignored with --heldout)
  std::string format = "text";
  FitArgs fit;                       // the torque model's options (degrees, formulation, ridge, ...)
};

int run_fit(const GlobalArgs&, const FitArgs&);
int run_eval(const GlobalArgs&, const EvalArgs&);
int run_pose(const GlobalArgs&, const PoseArgs&);
int run_bench(const GlobalArgs&, const BenchArgs&);
int run_synth(const GlobalArgs&, const SynthArgs&);
int run_stats(const GlobalArgs&, const StatsArgs&);

}  // namespace tsk::cli
