#include "sweep/slurm_tally.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "common/last_line.hpp"
#include "output/summary.hpp"
#include "sweep/results_csv.hpp"

namespace jamlab::sweep::slurm {

namespace fs = std::filesystem;

namespace {

std::string taskName(const JobRecord& job, long task) { return fmt::format("Slurm task {}_{}", job.job_id, task); }

std::string describe(const JobRecord& job, long task, const TaskState& state) {
  std::string text = taskName(job, task) + " " + state.state;
  if (!state.reason.empty() && state.reason != "None") text += " (" + state.reason + ")";
  return text;
}

// What a run its task ended without left to say: the record of its worker's death, which
// its task wrote (how, when, in which law, the log's last line), else its log's last line.
// A run with neither that had begun writing its directory was killed outright, its task
// with it (SIGKILL: Slurm's KillWait ran out after a cancel or time limit, or the node died).
std::string runsOwnRecord(const SweepPlan& plan, std::size_t run) {
  const std::string death = deathRecord(plan, run);
  if (!death.empty()) return death;
  const std::string last = lastLine(runLog(plan, run));
  if (!last.empty()) return last;
  std::error_code ignored;
  return fs::exists(partialDirectory(plan, run), ignored) ? "started, then killed before it could say why (SIGKILL?)"
                                                          : "did not start";
}

}  // namespace

Tally tally(const SweepPlan& plan, const std::optional<JobRecord>& job, const ArrayState& array) {
  Tally t;
  t.progress.total = plan.runs.size();
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    if (runFinished(plan, k)) {
      ++t.progress.done;
      const std::optional<output::RunSummary> summary = output::readSummary(plan.out / "runs" / plan.runs[k].name);
      if (summary && summary->completed()) {
        ++t.completed;
      } else {
        t.failed[k] = summary ? summary->error() : "its summary.json is not one jamlab wrote";
      }
      continue;
    }
    const fs::path directory = plan.out / "runs" / plan.runs[k].name;
    if (fs::exists(output::summaryPath(directory))) {
      // Finished under another configuration, build or SUMO: missing, as the sweep would redo it.
      t.missing[k] = fmt::format("stale ({}); running the sweep redoes it",
                                 mayReuse(directory, plan.runs[k].identity).reason);
      continue;
    }
    if (!job) {
      t.missing[k] = "not submitted to Slurm";
      continue;
    }
    const long task = taskOf(*job, k);
    if (!array.known) {
      t.missing[k] = fmt::format("{}: state unknown ({})", taskName(*job, task), array.error);
      continue;
    }
    const auto state = array.tasks.find(task);
    if (state == array.tasks.end()) {
      // Slurm keeps no record of a pending array task that is cancelled, and forgets ended
      // ones after MinJobAge where there is no accounting.
      t.lost[k] = fmt::format("{} has no record in Slurm (cancelled before it started or ended longer ago than "
                              "Slurm keeps jobs); the run: {}",
                              taskName(*job, task), runsOwnRecord(plan, k));
    } else if (isPending(state->second.state)) {
      ++t.progress.pending;
      t.active = true;
      t.missing[k] = describe(*job, task, state->second);
    } else if (isActive(state->second.state)) {
      ++t.progress.running;
      t.active = true;
      t.missing[k] = describe(*job, task, state->second);
    } else {
      t.lost[k] = describe(*job, task, state->second) + "; the run: " + runsOwnRecord(plan, k);
    }
  }
  t.progress.failed = t.failed.size() + t.lost.size();
  return t;
}

int finish(const SweepPlan& plan, const Tally& t) {
  fs::create_directories(plan.out);  // --collect before anything ran: every run missing
  writeResults(plan, t.lost, t.missing);
  const std::string name = sweepName(plan);
  for (const auto& failed : {t.failed, t.lost}) {
    for (const auto& [k, reason] : failed) fmt::print(stderr, "sweep {}: run {} failed: {}\n", name, plan.runs[k].name, reason);
  }
  std::map<std::string, std::size_t> why_missing;
  for (const auto& [k, reason] : t.missing) {
    // "Slurm task 12_3 PENDING (Priority)" counts as "PENDING (Priority)".
    const std::string prefix = "Slurm task ";
    const auto space = reason.find(' ', prefix.size());
    ++why_missing[reason.rfind(prefix, 0) == 0 && space != std::string::npos ? reason.substr(space + 1) : reason];
  }
  for (const auto& [reason, count] : why_missing) fmt::print(stderr, "sweep {}: {} runs missing: {}\n", name, count, reason);
  fmt::print(stderr, "sweep {}: {} runs, {} completed, {} failed, {} missing -> {}\n", name, plan.runs.size(),
             t.completed, t.progress.failed, t.missing.size(), (plan.out / "results.csv").string());
  return t.completed == plan.runs.size() ? 0 : 1;
}

}  // namespace jamlab::sweep::slurm
