#include "app/sweep_command.hpp"

#include "app/report_errors.hpp"
#include "app/run_command.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_lock.hpp"

namespace jamlab::app {

sweep::RunCommand runInWorker(const RunLimits& limits) {
  return [limits](const sweep::RunArguments& a) {
    return withErrorsReported(
        [&] { return runInterruptibly({a.experiment, a.overrides, a.override_base, a.out, {}, limits}); });
  };
}

int sweepHere(const sweep::SweepPlan& plan, int workers, const RunLimits& limits) {
  const sweep::SweepLock lock(plan.out);
  sweep::slurm::refuseIfArrayActive(plan);
  return sweep::runSweep(plan, workers, runInWorker(limits));
}

}  // namespace jamlab::app
