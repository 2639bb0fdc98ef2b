#pragma once
// `--slurm --wait` and `--collect --wait`: following a submitted array until no task is
// queued or running, with a local sweep's progress line.

#include "sweep/slurm_files.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::sweep::slurm {

// Queries Slurm every `poll_seconds`, prints the progress line when its counts change, and
// ends as finish() does once nothing is queued or running; 130 on SIGINT or SIGTERM (the
// array keeps running).
int waitFor(const SweepPlan& plan, const JobRecord& job, double poll_seconds);

}  // namespace jamlab::sweep::slurm
