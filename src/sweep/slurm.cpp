#include "sweep/slurm.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <map>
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

// Where each sweep's runs start in the array: the sweeps' runs one after the other.
std::vector<std::size_t> firstRuns(std::span<const SweepPlan> plans) {
  std::vector<std::size_t> first;
  std::size_t runs = 0;
  for (const SweepPlan& plan : plans) {
    first.push_back(runs);
    runs += plan.runs.size();
  }
  return first;
}

std::vector<long> unfinishedTasks(std::span<const SweepPlan> plans, const std::vector<std::size_t>& first,
                                  int runs_per_task) {
  std::vector<long> tasks;
  for (std::size_t p = 0; p < plans.size(); ++p) {
    for (std::size_t k = 0; k < plans[p].runs.size(); ++k) {
      const long task = taskOf({"", runs_per_task, first[p]}, k);
      if (!runFinished(plans[p], k) && (tasks.empty() || tasks.back() != task)) tasks.push_back(task);
    }
  }
  return tasks;
}

// Throws if an array of these tasks would need an index the cluster does not take (sbatch would
// refuse it), naming the --runs-per-task that would fit.
void refuseOverMaxArraySize(std::span<const SweepPlan> plans, const std::vector<std::size_t>& first,
                            const std::vector<long>& tasks, int runs_per_task, long max_array_size) {
  if (tasks.empty() || tasks.back() < max_array_size) return;
  // The last unfinished run's place in the array: with R runs a task its index is place / R.
  std::size_t last = 0;
  for (std::size_t p = plans.size(); p-- > 0 && last == 0;) {
    for (std::size_t k = plans[p].runs.size(); k-- > 0;) {
      if (!runFinished(plans[p], k)) {
        last = first[p] + k;
        break;
      }
    }
  }
  const std::size_t fitting = last / static_cast<std::size_t>(max_array_size) + 1;
  throw InputError(fmt::format(
      "--slurm: with --runs-per-task {} the array's task indices go up to {}, but the cluster's MaxArraySize is {} "
      "(indices 0 to {}); use --runs-per-task {} or more",
      runs_per_task, tasks.back(), max_array_size, max_array_size - 1, fitting));
}

// Throws if the recorded array still has tasks with runs of this sweep queued or running; Slurm must answer.
void refuseIfActive(const SweepPlan& plan, const JobRecord& job, const ArrayState& array) {
  const long first = taskOf(job, 0), last = taskOf(job, plan.runs.empty() ? 0 : plan.runs.size() - 1);
  std::size_t active = 0;
  for (const auto& [task, state] : array.tasks) active += task >= first && task <= last && isActive(state.state) ? 1 : 0;
  if (active > 0) {
    throw InputError(fmt::format(
        "{}: Slurm job {} of this sweep still has {} tasks queued or running; wait for it "
        "(`{}` shows what is done) or cancel it (scancel {})",
        plan.out.string(), job.job_id, active, collectCommand(plan), job.job_id));
  }
}

// Each recorded array's tasks, Slurm asked once an array.
class ArrayQueries {
 public:
  const ArrayState& of(const JobRecord& job) {
    const auto found = arrays_.find(job.job_id);
    return found != arrays_.end() ? found->second : arrays_.emplace(job.job_id, queryArray(job.job_id)).first->second;
  }

 private:
  std::map<std::string, ArrayState> arrays_;
};

int finishAll(std::span<const SweepPlan> plans, const std::vector<std::optional<JobRecord>>& jobs, bool ask_slurm) {
  ArrayQueries arrays;
  int status = 0;
  for (std::size_t p = 0; p < plans.size(); ++p) {
    const ArrayState& array = ask_slurm && jobs[p] ? arrays.of(*jobs[p]) : ArrayState{true, "", {}};
    status = std::max(status, finish(plans[p], tally(plans[p], jobs[p], array)));
  }
  return status;
}

void writeScripts(std::span<const SweepPlan> plans, const std::string& script) {
  for (const SweepPlan& plan : plans) {
    fs::create_directories(slurmDirectory(plan));
    writeAtomically(scriptFile(plan), script);
  }
}

std::size_t runCount(std::span<const SweepPlan> plans) {
  std::size_t runs = 0;
  for (const SweepPlan& plan : plans) runs += plan.runs.size();
  return runs;
}

}  // namespace

int submit(std::span<const SweepPlan> plans, const SlurmOptions& options, const fs::path& jamlab_binary) {
  const std::string name = sweepsName(plans);
  const std::vector<std::size_t> first = firstRuns(plans);
  const std::vector<long> tasks = unfinishedTasks(plans, first, options.runs_per_task);
  const std::size_t total = runCount(plans);
  if (options.dry_run) {
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, total);
      return 0;
    }
    writeScripts(plans, batchScript(plans, options, tasks, jamlab_binary));
    const fs::path script = scriptFile(plans.front());
    fmt::print(stderr, "sweep {}: batch script for {} array tasks written to {}; submit it with `sbatch {}`, then `{}`\n",
               name, tasks.size(), script.string(), script.string(), collectCommand(plans));
    return 0;
  }
  const fs::path sbatch = requireProgram("sbatch");
  requireProgram("squeue");
  refuseOverMaxArraySize(plans, first, tasks, options.runs_per_task, maxArraySize(requireProgram("scontrol")));
  std::vector<bool> existed;
  for (const SweepPlan& plan : plans) existed.push_back(fs::exists(plan.out));
  std::optional<JobRecord> job;
  std::size_t runs = 0;
  {
    std::deque<SweepLock> locks;  // a lock neither copies nor moves; a deque keeps each in place
    std::vector<std::optional<JobRecord>> previous;
    ArrayQueries arrays;
    for (const SweepPlan& plan : plans) {
      locks.emplace_back(plan.out);
      previous.push_back(readJobRecord(plan));
      if (previous.back()) {
        const ArrayState& array = arrays.of(*previous.back());
        if (!array.known) {
          throw InputError(fmt::format("--slurm: cannot check Slurm job {}: {}", previous.back()->job_id, array.error));
        }
        refuseIfActive(plan, *previous.back(), array);
      }
    }
    // The tasks take a summary.json as it is, so stale runs must be gone before they start.
    for (const SweepPlan& plan : plans) {
      const StaleRuns stale = clearStaleRuns(plan);
      if (!stale.empty()) fmt::print(stderr, "sweep {}: {}\n", sweepName(plan), stale.describe());
    }
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, total);
      return finishAll(plans, previous, false);
    }
    const std::string script = batchScript(plans, options, tasks, jamlab_binary);
    std::vector<bool> had_slurm_directory;
    for (const SweepPlan& plan : plans) had_slurm_directory.push_back(fs::exists(slurmDirectory(plan)));
    fs::create_directories(slurmDirectory(plans.front()));  // the tasks' --output goes there
    const ProgramResult submitted = runProgram(sbatch, {"--parsable"}, script);
    if (submitted.status != 0) {
      for (std::size_t p = 0; p < plans.size(); ++p) {
        if (!existed[p]) {
          fs::remove_all(plans[p].out);
        } else if (!had_slurm_directory[p]) {
          fs::remove_all(slurmDirectory(plans[p]));
        }
      }
      throw InputError(fmt::format("--slurm: sbatch failed: {}", submitted.reason()));
    }
    job = JobRecord{submitted.out.substr(0, submitted.out.find_first_of(";\n")), options.runs_per_task};
    writeScripts(plans, script);
    for (std::size_t p = 0; p < plans.size(); ++p) {
      writeJobRecord(plans[p], {job->job_id, job->runs_per_task, first[p]});
      for (std::size_t k = 0; k < plans[p].runs.size(); ++k) runs += runFinished(plans[p], k) ? 0 : 1;
    }
  }
  fmt::print(stderr, "sweep {}: {} runs submitted as Slurm job {} ({} array tasks, batch script {})\n", name, runs,
             job->job_id, tasks.size(), scriptFile(plans.front()).string());
  if (!options.wait) {
    fmt::print(stderr, "sweep {}: follow it with `squeue --jobs={}`; `{}` writes results.csv\n", name, job->job_id,
               collectCommand(plans));
    return 0;
  }
  std::vector<std::optional<JobRecord>> jobs;
  for (std::size_t p = 0; p < plans.size(); ++p) jobs.push_back(JobRecord{job->job_id, job->runs_per_task, first[p]});
  return waitFor(plans, jobs, options.poll_seconds);
}

int collect(std::span<const SweepPlan> plans, bool wait, double poll_seconds) {
  std::vector<std::optional<JobRecord>> jobs;
  for (const SweepPlan& plan : plans) jobs.push_back(readJobRecord(plan));
  const bool any = std::any_of(jobs.begin(), jobs.end(), [](const auto& job) { return job.has_value(); });
  if (wait && any) return waitFor(plans, jobs, poll_seconds);
  return finishAll(plans, jobs, true);
}

int runTask(std::span<const SweepPlan> plans, long task, int runs_per_task, int workers, const RunCommand& run_command) {
  const std::vector<std::size_t> first = firstRuns(plans);
  const std::size_t total = runCount(plans);
  const std::size_t from = static_cast<std::size_t>(task) * static_cast<std::size_t>(runs_per_task);
  if (task < 0 || from >= total) {
    throw InputError(fmt::format("--slurm-task {}: the sweep's {} runs make tasks 0 to {} of {} runs", task, total,
                                 (total - 1) / static_cast<std::size_t>(runs_per_task), runs_per_task));
  }
  // A hand-submitted array records itself, so that --collect finds it.
  if (const char* job_id = std::getenv("SLURM_ARRAY_JOB_ID")) {
    for (std::size_t p = 0; p < plans.size(); ++p) {
      const JobRecord record{job_id, runs_per_task, first[p]};
      const auto recorded = readJobRecord(plans[p]);
      if (!recorded || recorded->job_id != record.job_id || recorded->runs_per_task != record.runs_per_task ||
          recorded->first_run != record.first_run) {
        fs::create_directories(slurmDirectory(plans[p]));
        writeJobRecord(plans[p], record);
      }
    }
  }
  const std::size_t to = std::min(total, from + static_cast<std::size_t>(runs_per_task));
  std::vector<PlannedRun> todo;
  std::vector<std::size_t> touched;  // the sweeps with runs in this task
  for (std::size_t p = 0; p < plans.size(); ++p) {
    for (std::size_t k = 0; k < plans[p].runs.size(); ++k) {
      if (first[p] + k < from || first[p] + k >= to) continue;
      if (touched.empty() || touched.back() != p) touched.push_back(p);
      if (!runFinished(plans[p], k)) todo.push_back({p, k});
    }
  }
  const std::vector<WorkerOutcome> outcomes = runWorkers(plans, todo, (to - from) - todo.size(), 0, workers, run_command);
  const std::string name = fmt::format("{} task {}", sweepsName(plans), task);
  if (outcomes.front().interrupted) {
    fmt::print(stderr, "sweep {}: interrupted; resubmitting the sweep runs what is missing\n", name);
    return 130;
  }
  bool failed = false;
  std::vector<std::string> failures;
  for (const std::size_t p : touched) {
    failed = failed || !outcomes[p].errors.empty();
    const std::string text = failedText(plans[p], outcomes[p]);
    failures.push_back(plans.size() == 1 ? text : fmt::format("{}: {}", sweepName(plans[p]), text));
  }
  fmt::print(stderr, "sweep {}: runs {} to {}, {} run here, {}\n", name, from, to - 1, todo.size(),
             fmt::join(failures, "; "));
  return failed ? 1 : 0;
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
