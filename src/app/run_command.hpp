#pragma once
// `jamlab run`: one experiment file into its run directory, a line saying how it ended, and
// the exit status (0 completed, 1 failed, 2 bad input, 128 + the signal when interrupted).

#include <filesystem>
#include <string>
#include <vector>

#include "common/interrupt.hpp"
#include "common/run_limits.hpp"
#include "sumo/session.hpp"

namespace jamlab::app {

struct RunRequest {
  std::filesystem::path experiment;
  std::vector<std::string> overrides;
  std::filesystem::path override_base;  // relative paths in overrides: the current directory when empty
  std::filesystem::path out;            // default runs/<experiment name>
  sumo::LiveView live_view;
  RunLimits limits;  // --run-timeout, --run-memory; none by default
};

// Runs the request, stopping cleanly at the end of a step on SIGINT or SIGTERM (what a
// second one does: `second`; `jamlab run` is killed at once, a sweep's worker is not), and
// ending the process with exit status 124 past a limit it sets (common/run_limits.hpp).
// Throws InputError for bad input.
int runInterruptibly(const RunRequest& request, interrupt::SecondSignal second);

}  // namespace jamlab::app
