#pragma once
// The batch script of a Slurm sweep (slurm/sweep.sbatch): #SBATCH lines from the options,
// then the line that runs one array task's runs.

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/slurm.hpp"

namespace jamlab::sweep::slurm {

// The script for the given array tasks. Throws InputError for an option that an #SBATCH line
// cannot carry (spaces, quotes, a '%' in the output directory).
std::string batchScript(const SweepPlan& plan, const SlurmOptions& options, const std::vector<long>& tasks,
                        const std::filesystem::path& jamlab_binary);

}  // namespace jamlab::sweep::slurm
