#pragma once
// Sweeps on a Slurm cluster, through Slurm's own tools: the sweep's unfinished runs go to
// one job array (sbatch), each array task runs a fixed slice of the sweep's runs with the
// same worker code as a local sweep (runWorkers), into the same run directories (the
// cluster's shared file system), and squeue (sacct where accounting keeps ended jobs) says
// where each task stands. Several sweeps may share one array. Everything lives in the sweep directory:
//   slurm/sweep.sbatch    the batch script, to read, edit and submit by hand
//   slurm/job.json        the last array's job id, runs per task and the sweep's place in it (for --collect)
//   slurm/<job>_<task>.out what a task printed (of an array of several sweeps, in the first one's)
// Task i runs runs i*R .. i*R+R-1 (R runs per task, in results.csv's order, the sweeps one
// after the other) that are not finished yet, so the slices follow from the sweep files alone
// and a resubmission only lists the tasks that still have runs to do.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "common/run_limits.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

// What `jamlab sweep --slurm` asks of sbatch. Empty strings leave the cluster's defaults.
struct SlurmOptions {
  std::string partition;                      // --partition
  std::string time_limit;                     // --time per task, in Slurm's formats (minutes, H:MM:SS, D-HH)
  int cpus_per_task = 1;                      // --cpus-per-task; a task runs that many runs at once
  std::string memory;                         // --mem per task, e.g. "2G"
  int runs_per_task = 1;                      // runs in one array task
  int max_running = 0;                        // the array's %N, tasks at once; 0: no limit
  std::vector<std::string> sbatch_arguments;  // more #SBATCH lines, e.g. "--account=lab"
  bool dry_run = false;                       // write the batch script only
  bool wait = false;                          // follow the array, then write results.csv
  double poll_seconds = 10.0;                 // s between squeue queries while waiting
  RunLimits run_limits;                       // --run-timeout, --run-memory of each run, handed to the tasks
};

// `jamlab sweep FILE... --slurm`: submits the unfinished runs as one array (or, with dry_run,
// writes the batch script only) and, with wait, follows it and writes results.csv. Several
// sweep files make one array over their runs, one sweep after the other, each sweep keeping
// its directory, job record and results.csv. Returns 0 if all is done (or submitted) and no
// run failed, 1 otherwise, 130 if the wait was interrupted (the array keeps running). Throws
// InputError if Slurm is missing, the controller does not answer, or an array of one of these
// sweeps is still queued or running.
int submit(std::span<const SweepPlan> plans, const SlurmOptions& options, const std::filesystem::path& jamlab_binary);

// `jamlab sweep FILE... --collect`: each sweep's results.csv from whatever has finished; runs
// of tasks still queued or running are "missing", runs whose task ended without them "failed",
// each with Slurm's state and the run's own last line. With wait, it first follows the recorded
// arrays until no task is queued or running. Returns 0 if every run completed, else 1.
int collect(std::span<const SweepPlan> plans, bool wait, double poll_seconds);

// One array task (`jamlab sweep FILE... --slurm-task I`, as the batch script calls it).
int runTask(std::span<const SweepPlan> plans, long task, int runs_per_task, int workers, const RunCommand& run_command);

// A local sweep's guard: throws InputError if the sweep's last Slurm array still has tasks
// queued or running (both would write the same run directories).
void refuseIfArrayActive(const SweepPlan& plan);

}  // namespace jamlab::sweep::slurm
