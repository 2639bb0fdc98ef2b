#include "sweep/slurm_wait.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <thread>

#include "common/interrupt.hpp"
#include "sweep/slurm_queue.hpp"
#include "sweep/slurm_tally.hpp"

namespace jamlab::sweep::slurm {

int waitFor(const SweepPlan& plan, const JobRecord& job, double poll_seconds) {
  interrupt::install(interrupt::SecondSignal::is_caught);
  const std::string name = sweepName(plan);
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  std::optional<Clock::time_point> last_query;
  ArrayState array;
  std::size_t skipped = 0;  // finished before the wait, as a local sweep counts them
  for (std::size_t k = 0; k < plan.runs.size(); ++k) skipped += runFinished(plan, k) ? 1 : 0;
  std::string last_line;
  while (true) {
    if (interrupt::requested()) {
      fmt::print(stderr,
                 "sweep {}: stopped waiting; Slurm job {} keeps running (squeue --jobs={}); "
                 "`{}` writes results.csv from what has finished\n",
                 name, job.job_id, job.job_id, collectCommand(plan));
      return 130;
    }
    const bool query = !last_query || std::chrono::duration<double>(Clock::now() - *last_query).count() >= poll_seconds;
    if (query) {
      array = queryArray(job.job_id);
      last_query = Clock::now();
      if (!array.known) fmt::print(stderr, "sweep {}: cannot follow Slurm job {} ({}); retrying\n", name, job.job_id, array.error);
    }
    Tally t = tally(plan, job, array);
    const std::size_t done_here = t.progress.done > skipped ? t.progress.done - skipped : 0;
    const std::size_t left = t.progress.total - t.progress.done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    t.progress.skipped = skipped;
    t.progress.seconds_left = done_here > 0 ? elapsed / static_cast<double>(done_here) * static_cast<double>(left) : 0.0;
    const std::string line = progressLine(name, t.progress);
    // Printed when the counts change, not when only the estimate does.
    const std::string counts = line.substr(0, line.rfind(", about"));
    if (counts != last_line) {
      fmt::print(stderr, "{}\n", line);
      last_line = counts;
    }
    if (left == 0 || (query && array.known && !t.active)) return finish(plan, t);
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(std::min(1.0, poll_seconds) * 1000)));
  }
}

}  // namespace jamlab::sweep::slurm
