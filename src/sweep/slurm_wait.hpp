#pragma once
// `--slurm --wait` and `--collect --wait`: following submitted arrays until no task is
// queued or running, with a local sweep's progress line.

#include <optional>
#include <span>
#include <vector>

#include "sweep/slurm_files.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

// Queries Slurm every `poll_seconds` for each sweep's array (jobs[p] of plans[p]; none: not
// submitted), prints the progress line of all the sweeps when its counts change, and ends as
// finish() does for each once nothing is queued or running: 0 if every run completed, else 1;
// 130 on SIGINT or SIGTERM (the arrays keep running).
int waitFor(std::span<const SweepPlan> plans, const std::vector<std::optional<JobRecord>>& jobs, double poll_seconds);

}  // namespace jamlab::sweep::slurm
