#pragma once
// The Slurm files of a sweep directory (slurm.hpp lists them) and the job record: which array
// was submitted last, how many runs each of its tasks has and where the sweep's runs start in it.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

std::filesystem::path slurmDirectory(const SweepPlan& plan);  // <out>/slurm
std::filesystem::path scriptFile(const SweepPlan& plan);      // <out>/slurm/sweep.sbatch
std::string sweepName(const SweepPlan& plan);                 // the sweep file's stem, as messages name it

// The command that collects this sweep, its directory named (it need not be the default one);
// of several sweeps, their files (each names its own directory).
std::string collectCommand(const SweepPlan& plan);
std::string collectCommand(std::span<const SweepPlan> plans);

// Written whole under a name of its own, then renamed: readers see the old file or the new one.
void writeAtomically(const std::filesystem::path& file, const std::string& text);

// slurm/job.json.
struct JobRecord {
  std::string job_id;
  long runs_per_task;
  // The array's runs are its sweeps' runs one sweep after the other: this sweep's run k is the
  // array's run first_run + k (0 for an array of one sweep; absent in records before there were several).
  std::size_t first_run = 0;
};

// The array task that runs the sweep's run `run`.
long taskOf(const JobRecord& job, std::size_t run);

// None if the sweep has none; throws InputError if the file is not one jamlab wrote.
std::optional<JobRecord> readJobRecord(const SweepPlan& plan);
void writeJobRecord(const SweepPlan& plan, const JobRecord& record);

}  // namespace jamlab::sweep::slurm
