#pragma once
// Sweeps: the cross product of a few parameters over one base experiment, each run in a
// process of its own (libsumo holds one simulation per process), N at a time. A worker is
// forked from the sweep and runs `jamlab run` in it without exec: the shared libraries are
// loaded already, which saves each run jamlab's start-up (0.08 s CPU, docs/performance.md),
// and a binary rebuilt during a sweep cannot break its later runs. Each run's directory appears only once complete (see output::RunDirectory), so a
// sweep that is interrupted, even by kill -9, resumes where it stopped: finished runs are
// reused, but only if nothing that makes its numbers changed since (run_reuse.hpp: the
// resolved configuration, jamlab's version and build, SUMO's version); any other is redone
// and the progress line says how many and why. One results.csv collects the summaries, in the order of the cross product.
// Several sweeps may share one pool of workers (`jamlab sweep A.toml B.toml -j N`): each
// keeps its own directory, reuse and results.csv, and the loader's start-up is paid once.
//
// A sweep file (TOML; docs/file-formats.md documents it with results.csv):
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
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sweep/run_reuse.hpp"

namespace jamlab::sweep {

struct SweepRun {
  std::string name;                    // directory name: key=value pairs
  std::vector<std::string> values;     // one per axis, as shown in results.csv
  std::vector<std::string> overrides;  // key=value for `jamlab run --set`
  RunIdentity identity;                // what its summary.json must record for the run to be reused
};

struct SweepPlan {
  std::filesystem::path source;
  std::filesystem::path experiment;
  std::filesystem::path out;
  // The sweep file's directory: a relative path in [set] or [[vary]] resolves against it,
  // as one in the experiment file resolves against the experiment's.
  std::filesystem::path override_base;
  std::vector<std::string> axes;  // keys
  std::vector<SweepRun> runs;
  // `--prune`: remove the directories under runs/ that are no run of this sweep (left by an
  // earlier, wider sweep in the same directory), and their logs.
  bool prune = false;
};

// Which runs' configurations loadSweep checks before anything runs.
enum class RunCheck {
  every_run,  // a sweep, a submission: bad input stops it before anything runs
  none,       // a Slurm array task: the sweep was checked when submitted, and each run checks its own
};

// Reads a sweep file and checks the runs' configurations; throws InputError. `extra_set` (key=value,
// as --set takes them) adds to the file's [set] table, replacing a key it sets; an axis's key
// is refused there. Relative paths in it resolve against the sweep file's directory, as in [set].
SweepPlan loadSweep(const std::filesystem::path& file, const std::filesystem::path& out_override = {},
                    RunCheck check = RunCheck::every_run, const std::vector<std::string>& extra_set = {});
// The same from a sweep file's text: `file` names it (in messages, as the sweep's name and as
// what relative paths resolve against) and need not exist (the Python module's sweep of a dict).
SweepPlan loadSweepText(std::string_view text, const std::filesystem::path& file,
                        const std::filesystem::path& out_override, RunCheck check, const std::vector<std::string>& extra_set);

// One run of a sweep, as `jamlab run <experiment> --set <override>... --out <out>` gets it.
struct RunArguments {
  std::filesystem::path experiment;
  std::vector<std::string> overrides;
  std::filesystem::path override_base;  // what the overrides' relative paths resolve against
  std::filesystem::path out;
};

// What a worker does: `jamlab run` on these arguments, returning its exit status. Called in
// the forked worker, with stdout and stderr on the run's log, and SIGINT and SIGTERM blocked
// until it installs its handler (interrupt::install), so one that comes sooner waits for it.
using RunCommand = std::function<int(const RunArguments& arguments)>;

// Finished run directories that may not stand in for their run (sweep::mayReuse: another
// configuration, jamlab build or SUMO version) are removed before a sweep or a submission
// runs anything; what was removed and why, counted by reason. Directories under runs/ that
// are no run of this sweep are named (and removed with SweepPlan::prune): they are never in
// results.csv, but a reader of runs/ would take them for this sweep's.
struct StaleRuns {
  std::size_t count = 0;
  std::map<std::string, std::size_t> reasons;
  std::vector<std::string> others;  // directory names under runs/ of no run of this sweep
  bool pruned = false;              // `others` were removed
  bool empty() const { return count == 0 && others.empty(); }
  // "redoing 4 finished runs: 4 configuration changed: circuit.laps", and a line on `others`
  std::string describe() const;
};
StaleRuns clearStaleRuns(const SweepPlan& plan);

// Whether a run is done and is not run again: its directory (committed only when the run
// ended) has a summary.json that sweep::mayReuse accepts for the run as it would be now.
// The one rule every sweep (local, Slurm submission, task, collection) uses; an array task
// (RunCheck::none) knows no run's identity and takes a summary.json as it is, its
// submission having cleared the stale ones.
bool runFinished(const SweepPlan& plan, std::size_t run);

// The run's log in the sweep directory: its worker's stdout and stderr.
std::filesystem::path runLog(const SweepPlan& plan, std::size_t run);

// Where a sweep stands, as its progress line shows it.
struct Progress {
  std::size_t done;     // runs with a result, including those skipped as finished
  std::size_t total;    // runs in the sweep
  std::size_t running;  // runs started and not ended
  std::size_t pending;  // runs waiting for a worker (or, on Slurm, for their task)
  std::size_t failed;
  std::size_t skipped;  // finished before this sweep started
  double seconds_left;
  std::size_t redone = 0;  // finished runs found stale and run again
};
std::string progressLine(const std::string& sweep_name, const Progress& progress);

// How progress lines name the sweeps: one by its file's stem, several by the first's and a count.
std::string sweepsName(std::span<const SweepPlan> plans);

// A run of one of the sweeps a pool of workers serves: plans[plan].runs[run].
struct PlannedRun {
  std::size_t plan;
  std::size_t run;
};

// The runs `todo` of `plans`, `workers` processes at once, each forked to run `run_command`;
// a progress line on stderr after each, counting `skipped` runs (finished before) as done,
// then `plan_done(p, outcome)` if that was the last of plan p's runs in `todo`.
// SIGINT or SIGTERM stop it: the runs under way are stopped (each removes its partial
// directory) and `interrupted` is set. The outcomes are one per plan.
struct WorkerOutcome {
  // Runs that exited non-zero: their log's last line; or, for a worker that died during its
  // run, how, when, in which law and its log's last line (the record in its marker).
  std::map<std::size_t, std::string> errors;
  std::map<std::size_t, std::string> deaths;  // of those, the workers that died: how ("aborted (SIGABRT)")
  bool interrupted = false;
};
using PlanDone = std::function<void(std::size_t plan, const WorkerOutcome& outcome)>;
std::vector<WorkerOutcome> runWorkers(std::span<const SweepPlan> plans, const std::vector<PlannedRun>& todo,
                                      std::size_t skipped, std::size_t redone, int workers, const RunCommand& run_command,
                                      const PlanDone& plan_done = {});

// "2 failed (robots=4: killed by signal 11 (SIGSEGV))": the failed runs of a summary line,
// with how each worker that died did (three at most; results.csv has every record).
std::string failedText(const SweepPlan& plan, const WorkerOutcome& outcome);

// The record a run's worker left in its partial directory when it died (the sweep's or a
// Slurm task's): how, when, in which law, its log's last line. Empty if there is none.
std::string deathRecord(const SweepPlan& plan, std::size_t run);

// Where a run is written until it completes (`runs/<name>.partial`, output::RunDirectory).
std::filesystem::path partialDirectory(const SweepPlan& plan, std::size_t run);

// Runs what is not finished yet of every plan with `workers` worker processes in all and
// writes each plan's results.csv. Returns 0 if every run succeeded, 1 if any failed, 130 if
// interrupted (then no results.csv is written).
int runSweeps(std::span<const SweepPlan> plans, int workers, const RunCommand& run_command);

// Sweeps that share workers must not share a directory: throws InputError naming the two files.
void refuseSharedDirectories(std::span<const SweepPlan> plans);

}  // namespace jamlab::sweep
