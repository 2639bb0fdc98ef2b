#pragma once
// `jamlab sweep` on this machine, for the program and the Python module alike (one way to
// run a sweep's runs): each run in a worker forked from the caller, running exactly what
// `jamlab run` runs.

#include "common/run_limits.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::app {

// What runs one run of a sweep in its worker, as `jamlab run` does it, within the user's
// limits (--run-timeout, --run-memory; none by default).
sweep::RunCommand runInWorker(const RunLimits& limits);

// Runs the plan's unfinished runs `workers` at once and writes results.csv (sweep::runSweep),
// holding the sweep directory's lock and refusing while a Slurm array of the same sweep is
// active. Returns runSweep's status: 0 all succeeded, 1 some failed, 130 interrupted.
int sweepHere(const sweep::SweepPlan& plan, int workers, const RunLimits& limits = {});

}  // namespace jamlab::app
