#pragma once
// `jamlab sweep` on this machine, for the program and the Python module alike (one way to
// run a sweep's runs): each run in a worker forked from the caller, running exactly what
// `jamlab run` runs.

#include "sweep/sweep.hpp"

namespace jamlab::app {

// One run of a sweep in its worker, as `jamlab run` does it; its exit status.
int runInWorker(const sweep::RunArguments& arguments);

// Runs the plan's unfinished runs `workers` at once and writes results.csv (sweep::runSweep),
// holding the sweep directory's lock and refusing while a Slurm array of the same sweep is
// active. Returns runSweep's status: 0 all succeeded, 1 some failed, 130 interrupted.
int sweepHere(const sweep::SweepPlan& plan, int workers);

}  // namespace jamlab::app
