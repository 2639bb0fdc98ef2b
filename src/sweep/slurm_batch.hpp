#pragma once
// The batch script of a Slurm sweep (slurm/sweep.sbatch): #SBATCH lines from the options,
// then the line that runs one array task's runs. An array of several sweeps has one script,
// in each sweep's slurm/ directory, and its tasks' output in the first sweep's.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "sweep/slurm.hpp"

namespace jamlab::sweep::slurm {

// The script for the given array tasks. Throws InputError for an option that an #SBATCH line
// cannot carry (spaces, quotes, a '%' in the output directory).
std::string batchScript(std::span<const SweepPlan> plans, const SlurmOptions& options, const std::vector<long>& tasks,
                        const std::filesystem::path& jamlab_binary);

}  // namespace jamlab::sweep::slurm
