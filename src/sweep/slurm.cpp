#include "sweep/slurm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <optional>

#include "common/errors.hpp"
#include "sweep/external_program.hpp"
#include "sweep/run_reuse.hpp"
#include "sweep/slurm_batch.hpp"
#include "sweep/slurm_files.hpp"
#include "sweep/slurm_queue.hpp"
#include "sweep/slurm_tally.hpp"
#include "sweep/slurm_wait.hpp"
#include "sweep/sweep_lock.hpp"

namespace jamlab::sweep::slurm {
namespace {

namespace fs = std::filesystem;

fs::path requireProgram(const std::string& program) {
  const auto found = findOnPath(program);
  if (!found) throw InputError(fmt::format("--slurm: {} is not on PATH (is Slurm installed?)", program));
  return *found;
}

std::vector<long> unfinishedTasks(const SweepPlan& plan, int runs_per_task) {
  std::vector<long> tasks;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const long task = static_cast<long>(k) / runs_per_task;
    if (!runFinished(plan, k) && (tasks.empty() || tasks.back() != task)) tasks.push_back(task);
  }
  return tasks;
}

// Throws if the recorded array still has tasks queued or running; Slurm must answer.
void refuseIfActive(const SweepPlan& plan, const JobRecord& job, const ArrayState& array) {
  std::size_t active = 0;
  for (const auto& [task, state] : array.tasks) active += isActive(state.state) ? 1 : 0;
  if (active > 0) {
    throw InputError(fmt::format(
        "{}: Slurm job {} of this sweep still has {} tasks queued or running; wait for it "
        "(`{}` shows what is done) or cancel it (scancel {})",
        plan.out.string(), job.job_id, active, collectCommand(plan), job.job_id));
  }
}

}  // namespace

int submit(const SweepPlan& plan, const SlurmOptions& options, const fs::path& jamlab_binary) {
  const std::string name = sweepName(plan);
  const std::vector<long> tasks = unfinishedTasks(plan, options.runs_per_task);
  if (options.dry_run) {
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, plan.runs.size());
      return 0;
    }
    const std::string script = batchScript(plan, options, tasks, jamlab_binary);
    fs::create_directories(slurmDirectory(plan));
    writeAtomically(scriptFile(plan), script);
    fmt::print(stderr, "sweep {}: batch script for {} array tasks written to {}; submit it with `sbatch {}`, then `{}`\n",
               name, tasks.size(), scriptFile(plan).string(), scriptFile(plan).string(), collectCommand(plan));
    return 0;
  }
  const fs::path sbatch = requireProgram("sbatch");
  requireProgram("squeue");
  const bool existed = fs::exists(plan.out);
  std::optional<JobRecord> job;
  {
    const SweepLock lock(plan.out);
    const auto previous = readJobRecord(plan);
    if (previous) {
      const ArrayState array = queryArray(previous->job_id);
      if (!array.known) throw InputError(fmt::format("--slurm: cannot check Slurm job {}: {}", previous->job_id, array.error));
      refuseIfActive(plan, *previous, array);
    }
    // The tasks take a summary.json as it is, so stale runs must be gone before they start.
    const StaleRuns stale = clearStaleRuns(plan);
    if (!stale.empty()) fmt::print(stderr, "sweep {}: {}\n", name, stale.describe());
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, plan.runs.size());
      return finish(plan, tally(plan, previous, ArrayState{true, "", {}}));
    }
    const std::string script = batchScript(plan, options, tasks, jamlab_binary);
    const bool had_slurm_directory = fs::exists(slurmDirectory(plan));
    fs::create_directories(slurmDirectory(plan));  // the tasks' --output goes there
    const ProgramResult submitted = runProgram(sbatch, {"--parsable"}, script);
    if (submitted.status != 0) {
      if (!existed) {
        fs::remove_all(plan.out);
      } else if (!had_slurm_directory) {
        fs::remove_all(slurmDirectory(plan));
      }
      throw InputError(fmt::format("--slurm: sbatch failed: {}", submitted.reason()));
    }
    job = JobRecord{submitted.out.substr(0, submitted.out.find_first_of(";\n")), options.runs_per_task};
    writeAtomically(scriptFile(plan), script);
    writeJobRecord(plan, *job);
  }
  std::size_t runs = 0;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) runs += runFinished(plan, k) ? 0 : 1;
  fmt::print(stderr, "sweep {}: {} runs submitted as Slurm job {} ({} array tasks, batch script {})\n", name, runs,
             job->job_id, tasks.size(), scriptFile(plan).string());
  if (!options.wait) {
    fmt::print(stderr, "sweep {}: follow it with `squeue --jobs={}`; `{}` writes results.csv\n", name, job->job_id,
               collectCommand(plan));
    return 0;
  }
  return waitFor(plan, *job, options.poll_seconds);
}

int collect(const SweepPlan& plan, bool wait, double poll_seconds) {
  const auto job = readJobRecord(plan);
  if (wait && job) return waitFor(plan, *job, poll_seconds);
  return finish(plan, tally(plan, job, job ? queryArray(job->job_id) : ArrayState{true, "", {}}));
}

int runTask(const SweepPlan& plan, long task, int runs_per_task, int workers, const RunCommand& run_command) {
  const std::size_t from = static_cast<std::size_t>(task) * static_cast<std::size_t>(runs_per_task);
  if (task < 0 || from >= plan.runs.size()) {
    throw InputError(fmt::format("--slurm-task {}: the sweep's {} runs make tasks 0 to {} of {} runs", task,
                                 plan.runs.size(), (plan.runs.size() - 1) / static_cast<std::size_t>(runs_per_task),
                                 runs_per_task));
  }
  // A hand-submitted array records itself, so that --collect finds it.
  if (const char* job_id = std::getenv("SLURM_ARRAY_JOB_ID")) {
    const auto recorded = readJobRecord(plan);
    if (!recorded || recorded->job_id != job_id || recorded->runs_per_task != runs_per_task) {
      fs::create_directories(slurmDirectory(plan));
      writeJobRecord(plan, {job_id, runs_per_task});
    }
  }
  const std::size_t to = std::min(plan.runs.size(), from + static_cast<std::size_t>(runs_per_task));
  std::vector<PlannedRun> todo;
  for (std::size_t k = from; k < to; ++k) {
    if (!runFinished(plan, k)) todo.push_back({0, k});
  }
  const WorkerOutcome outcome = runWorkers({&plan, 1}, todo, (to - from) - todo.size(), 0, workers, run_command).front();
  const std::string name = fmt::format("{} task {}", sweepName(plan), task);
  if (outcome.interrupted) {
    fmt::print(stderr, "sweep {}: interrupted; resubmitting the sweep runs what is missing\n", name);
    return 130;
  }
  fmt::print(stderr, "sweep {}: runs {} to {}, {} run here, {}\n", name, from, to - 1, todo.size(),
             failedText(plan, outcome));
  return outcome.errors.empty() ? 0 : 1;
}

void refuseIfArrayActive(const SweepPlan& plan) {
  const auto job = readJobRecord(plan);
  if (!job) return;
  const ArrayState array = queryArray(job->job_id);
  if (!array.known) {
    fmt::print(stderr, "sweep {}: cannot check whether Slurm job {} of this sweep still runs ({}); running locally\n",
               sweepName(plan), job->job_id, array.error);
    return;
  }
  refuseIfActive(plan, *job, array);
}

}  // namespace jamlab::sweep::slurm
