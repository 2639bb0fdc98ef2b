#include "app/sweep_command.hpp"

#include <deque>

#include "app/report_errors.hpp"
#include "app/run_command.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep_lock.hpp"

namespace jamlab::app {

sweep::RunCommand runInWorker(const RunLimits& limits) {
  return [limits](const sweep::RunArguments& a) {
    return withErrorsReported(
        [&] {
          return runInterruptibly({a.experiment, a.overrides, a.override_base, a.out, {}, limits},
                                  interrupt::SecondSignal::repeats_are_caught);
        });
  };
}

int sweepHere(std::span<const sweep::SweepPlan> plans, int workers, const RunLimits& limits) {
  std::deque<sweep::SweepLock> locks;  // a lock neither copies nor moves; a deque keeps each in place
  for (const sweep::SweepPlan& plan : plans) {
    locks.emplace_back(plan.out);
    sweep::slurm::refuseIfArrayActive(plan);
  }
  return sweep::runSweeps(plans, workers, runInWorker(limits));
}

}  // namespace jamlab::app
