#pragma once
// The Slurm files of a sweep directory (slurm.hpp lists them) and the job record: which array
// was submitted last and how many runs each of its tasks has.

#include <filesystem>
#include <optional>
#include <string>

#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

std::filesystem::path slurmDirectory(const SweepPlan& plan);  // <out>/slurm
std::filesystem::path scriptFile(const SweepPlan& plan);      // <out>/slurm/sweep.sbatch
std::string sweepName(const SweepPlan& plan);                 // the sweep file's stem, as messages name it

// The command that collects this sweep, its directory named (it need not be the default one).
std::string collectCommand(const SweepPlan& plan);

// Written whole under a name of its own, then renamed: readers see the old file or the new one.
void writeAtomically(const std::filesystem::path& file, const std::string& text);

// slurm/job.json.
struct JobRecord {
  std::string job_id;
  long runs_per_task;
};

// None if the sweep has none; throws InputError if the file is not one jamlab wrote.
std::optional<JobRecord> readJobRecord(const SweepPlan& plan);
void writeJobRecord(const SweepPlan& plan, const JobRecord& record);

}  // namespace jamlab::sweep::slurm
