// jamlab: experiments on congestion of circulating robots, driven through SUMO.
//
//   jamlab run experiments/<name>.toml [--set key=value]... [--out DIR]
//
// Exit status: 0 done; 2 bad input (nothing written); 1 the run failed (its directory
// says why); 128 + the signal's number when SIGINT or SIGTERM stopped it (nothing written).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/run_experiment.hpp"
#include "common/errors.hpp"
#include "config/experiment.hpp"

namespace {

namespace fs = std::filesystem;
using namespace jamlab;

// The signal that asked us to stop, 0 while none has. Set by the handler, read between
// steps: a flag is all an async-signal-safe handler may touch.
volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void onInterrupt(int signal) { interrupt_signal = signal; }

// SA_RESETHAND: a second Ctrl-C kills at once, for a run that no longer gets to its next step.
void installInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string_view signalName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

struct RunRequest {
  fs::path experiment;
  std::vector<std::string> overrides;
  fs::path out;
};

int interrupted(const fs::path& destination) {
  fmt::print(stderr, "jamlab: interrupted by {}; nothing written to {}\n", signalName(interrupt_signal),
             destination.string());
  return 128 + interrupt_signal;
}

int runCommand(const RunRequest& request) {
  const config::Experiment experiment = config::loadExperiment(request.experiment, request.overrides);
  const fs::path destination = request.out.empty() ? fs::path("runs") / experiment.name : request.out;
  if (interrupt_signal != 0) return interrupted(destination);

  const app::RunOutcome outcome =
      app::runExperiment(experiment, destination, [] { return interrupt_signal != 0; });
  const circuit::CircuitResults& r = outcome.results;
  switch (outcome.status) {
    case app::RunStatus::interrupted: return interrupted(destination);
    case app::RunStatus::failed:
      fmt::print(stderr, "jamlab: run failed: {} (see {})\n", outcome.error, (outcome.directory / "summary.json").string());
      return kExitSimulationError;
    case app::RunStatus::completed: break;
  }
  fmt::print("{}: {} robots, {} laps, control {}: circulating time {:.0f} s, mean velocity {:.3f} m/s, "
             "{} collisions, {} teleports ({:.1f} s wall) -> {}\n",
             experiment.name, experiment.circuit.robots, experiment.circuit.laps,
             control::lawName(experiment.run.control), r.circulating_time, r.mean_velocity, r.collisions,
             r.teleports, outcome.wall_time, destination.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jamlab: congestion experiments with circulating robots in SUMO"};
  app.require_subcommand(1);

  RunRequest request;
  CLI::App* run = app.add_subcommand("run", "Run one experiment file");
  run->add_option("experiment", request.experiment, "Experiment file (TOML)")->required();
  run->add_option("--set", request.overrides, "Override a parameter: key=value (repeatable)")->take_all();
  run->add_option("--out", request.out, "Run directory (default: runs/<experiment name>); replaced if it exists");

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "jamlab: error: {}\n", e.what());
    return kExitInputError;
  }

  installInterruptHandlers();
  try {
    return runCommand(request);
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
