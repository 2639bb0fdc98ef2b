#pragma once
// Sweeps: the cross product of a few parameters over one base experiment, run as
// independent `jamlab run` processes (libsumo holds one simulation per process), N at a
// time. Each run's directory appears only once complete (see output::RunDirectory), so a
// sweep that is interrupted, even by kill -9, resumes where it stopped: finished runs are
// skipped. One results.csv collects the summaries, in the order of the cross product.
//
// A sweep file (TOML):
//   experiment = "circuit-acc1-20.toml"   # the base, relative to the sweep file
//   out = "../results/fig5"               # optional; default runs/<sweep name>
//   [set]                                 # optional overrides for every run
//   output.trajectory = false
//   [[vary]]                              # one table per axis, outermost first
//   key = "control"
//   values = ["previous", "acc1", "acc2"]
//   [[vary]]
//   key = "circuit.robots"
//   from = 1                              # or: from, to (inclusive), step (default 1)
//   to = 20

#include <filesystem>
#include <string>
#include <vector>

namespace jamlab::sweep {

struct SweepRun {
  std::string name;                    // directory name: key=value pairs
  std::vector<std::string> values;     // one per axis, as shown in results.csv
  std::vector<std::string> overrides;  // key=value for `jamlab run --set`
};

struct SweepPlan {
  std::filesystem::path source;
  std::filesystem::path experiment;
  std::filesystem::path out;
  std::vector<std::string> axes;  // keys
  std::vector<SweepRun> runs;
};

// Reads a sweep file and checks every run's configuration; throws InputError.
SweepPlan loadSweep(const std::filesystem::path& file, const std::filesystem::path& out_override = {});

// Runs what is not done yet with `workers` processes of `jamlab` and writes results.csv.
// Returns 0 if every run succeeded, 1 if any failed.
int runSweep(const SweepPlan& plan, int workers, const std::filesystem::path& jamlab);

}  // namespace jamlab::sweep
