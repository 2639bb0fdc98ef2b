#pragma once
// Every run of a Slurm sweep sorted by what its files and its task's state say, and the end
// of a submission or collection: results.csv and what is not in it.

#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "sweep/slurm_files.hpp"
#include "sweep/slurm_queue.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

struct Tally {
  Progress progress{};
  std::size_t completed = 0;
  std::map<std::size_t, std::string> lost;     // failed without a summary: Slurm's state and the run's last line
  std::map<std::size_t, std::string> missing;  // not run yet: why
  std::map<std::size_t, std::string> failed;   // failed with a summary: its error
  bool active = false;                         // some task is queued or running
};

// `job`: the sweep's last array, if it has one; `array`: its tasks as Slurm reports them.
Tally tally(const SweepPlan& plan, const std::optional<JobRecord>& job, const ArrayState& array);

// Writes results.csv and says on stderr what failed and what is missing; 0 if every run completed.
int finish(const SweepPlan& plan, const Tally& tally);

}  // namespace jamlab::sweep::slurm
