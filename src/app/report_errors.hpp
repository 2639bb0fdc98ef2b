#pragma once
// How a command's exceptions end it: one line on stderr and the exit status
// (README, "Running experiments").

#include <fmt/format.h>

#include <exception>

#include "common/errors.hpp"

namespace jamlab::app {

// Runs a command, turning what it throws into its one-line message and exit status.
template <class Command>
int withErrorsReported(Command&& command) {
  try {
    return command();
  } catch (const InputError& e) {
    fmt::print(stderr, "jamlab: error: {}\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    // SimulationError outside the run itself (writing the summary, committing the
    // directory) and anything unforeseen: a failure, never a crash.
    fmt::print(stderr, "jamlab: failed: {}\n", e.what());
    return kExitSimulationError;
  }
}

}  // namespace jamlab::app
