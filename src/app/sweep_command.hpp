#pragma once
// `jamlab sweep` on this machine, for the program and the Python module alike (one way to
// run a sweep's runs): each run in a worker forked from the caller, running exactly what
// `jamlab run` runs.

#include <span>

#include "common/run_limits.hpp"
#include "sweep/sweep.hpp"

namespace jamlab::app {

// What runs one run of a sweep in its worker, as `jamlab run` does it, within the user's
// limits (--run-timeout, --run-memory; none by default).
sweep::RunCommand runInWorker(const RunLimits& limits);

// Runs the plans' unfinished runs `workers` at once in all and writes each results.csv
// (sweep::runSweeps; the caller has refused plans that share a directory), holding each sweep
// directory's lock and refusing while a Slurm array of one of the sweeps is active. Returns
// runSweeps's status: 0 all succeeded, 1 some failed, 130 interrupted.
int sweepHere(std::span<const sweep::SweepPlan> plans, int workers, const RunLimits& limits = {});
inline int sweepHere(const sweep::SweepPlan& plan, int workers, const RunLimits& limits = {}) {
  return sweepHere({&plan, 1}, workers, limits);
}

}  // namespace jamlab::app
