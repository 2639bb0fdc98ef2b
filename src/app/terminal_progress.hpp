#pragma once
// A run's progress line on a terminal.

#include "app/run_experiment.hpp"

namespace jamlab::app {

// One progress line on stderr, rewritten in place, when stderr is a terminal; nothing
// otherwise (a pipe, a file, a sweep's worker, whose stderr is its run's log).
ProgressReport terminalProgress();

}  // namespace jamlab::app
