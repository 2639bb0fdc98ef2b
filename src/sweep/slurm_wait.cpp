#include "sweep/slurm_wait.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "common/interrupt.hpp"
#include "sweep/slurm_queue.hpp"
#include "sweep/slurm_tally.hpp"

namespace jamlab::sweep::slurm {

int waitFor(std::span<const SweepPlan> plans, const std::vector<std::optional<JobRecord>>& jobs, double poll_seconds) {
  interrupt::install(interrupt::SecondSignal::is_caught);
  const std::string name = sweepsName(plans);
  std::set<std::string> job_ids;
  for (const auto& job : jobs) {
    if (job) job_ids.insert(job->job_id);
  }
  const std::string ids = fmt::format("{}", fmt::join(job_ids, ","));
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  std::optional<Clock::time_point> last_query;
  std::map<std::string, ArrayState> arrays;
  bool all_known = false;
  std::size_t skipped = 0;  // finished before the wait, as a local sweep counts them
  for (const SweepPlan& plan : plans) {
    for (std::size_t k = 0; k < plan.runs.size(); ++k) skipped += runFinished(plan, k) ? 1 : 0;
  }
  std::string last_line;
  while (true) {
    if (interrupt::requested()) {
      fmt::print(stderr,
                 "sweep {}: stopped waiting; Slurm job {} keeps running (squeue --jobs={}); "
                 "`{}` writes results.csv from what has finished\n",
                 name, ids, ids, collectCommand(plans));
      return 130;
    }
    const bool query = !last_query || std::chrono::duration<double>(Clock::now() - *last_query).count() >= poll_seconds;
    if (query) {
      all_known = true;
      for (const std::string& id : job_ids) {
        arrays[id] = queryArray(id);
        if (!arrays[id].known) {
          fmt::print(stderr, "sweep {}: cannot follow Slurm job {} ({}); retrying\n", name, id, arrays[id].error);
        }
        all_known = all_known && arrays[id].known;
      }
      last_query = Clock::now();
    }
    std::vector<Tally> tallies;
    Progress progress{};
    bool active = false;
    for (std::size_t p = 0; p < plans.size(); ++p) {
      tallies.push_back(tally(plans[p], jobs[p], jobs[p] ? arrays[jobs[p]->job_id] : ArrayState{true, "", {}}));
      const Progress& t = tallies.back().progress;
      progress.done += t.done;
      progress.total += t.total;
      progress.running += t.running;
      progress.pending += t.pending;
      progress.failed += t.failed;
      active = active || tallies.back().active;
    }
    const std::size_t done_here = progress.done > skipped ? progress.done - skipped : 0;
    const std::size_t left = progress.total - progress.done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    progress.skipped = skipped;
    progress.seconds_left = done_here > 0 ? elapsed / static_cast<double>(done_here) * static_cast<double>(left) : 0.0;
    const std::string line = progressLine(name, progress);
    // Printed when the counts change, not when only the estimate does.
    const std::string counts = line.substr(0, line.rfind(", about"));
    if (counts != last_line) {
      fmt::print(stderr, "{}\n", line);
      last_line = counts;
    }
    if (left == 0 || (query && all_known && !active)) {
      int status = 0;
      for (std::size_t p = 0; p < plans.size(); ++p) status = std::max(status, finish(plans[p], tallies[p]));
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(std::min(1.0, poll_seconds) * 1000)));
  }
}

}  // namespace jamlab::sweep::slurm
