#include "app/run_command.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <string_view>

#include "app/run_experiment.hpp"
#include "app/terminal_progress.hpp"
#include "common/errors.hpp"
#include "common/interrupt.hpp"
#include "config/experiment.hpp"

namespace jamlab::app {
namespace {

namespace fs = std::filesystem;

std::string_view signalName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

int interrupted(const fs::path& destination) {
  fmt::print(stderr, "jamlab: interrupted by {}; nothing written to {}\n", signalName(interrupt::signal()),
             destination.string());
  return 128 + interrupt::signal();
}

int runCommand(const RunRequest& request) {
  const config::Experiment experiment = config::loadExperiment(request.experiment, request.overrides, request.override_base);
  if (request.live_view.enabled) sumo::checkLiveViewPossible();
  const fs::path destination = request.out.empty() ? fs::path("runs") / experiment.name : request.out;
  checkDestination(destination, "--out");
  if (interrupt::requested()) return interrupted(destination);

  const ProgressReport progress = terminalProgress();
  const RunOutcome outcome = runExperiment(
      experiment, destination, [] { return interrupt::requested(); }, request.live_view, progress);
  if (progress) fmt::print(stderr, "\r\033[K");  // the progress line gives way to the result
  if (outcome.status != RunStatus::interrupted) {
    for (const std::string& warning : outcome.warnings) fmt::print(stderr, "jamlab: warning: {}\n", warning);
  }
  switch (outcome.status) {
    case RunStatus::interrupted: return interrupted(destination);
    case RunStatus::failed:
      fmt::print(stderr, "jamlab: run failed: {} (see {})\n", outcome.error, (outcome.directory / "summary.json").string());
      return kExitSimulationError;
    case RunStatus::completed: break;
  }
  const bool plant = experiment.run.scenario == config::ScenarioKind::plant;
  const char* time_key = plant ? "operation_time" : "circulating_time";
  const auto& r = outcome.results;
  std::string control = "control " + config::controlName(experiment.run);
  if (!experiment.fleets.empty()) {
    control = "fleets";
    for (const config::FleetSettings& f : experiment.fleets) {
      control += fmt::format("{} {} x{} {}{}", control == "fleets" ? "" : ",", f.name, f.count,
                             f.human_until > 0.0 ? fmt::format("{} then ", f.human_model.name()) : "", f.control.name());
    }
  }
  // A circuit run its duration cut short of its laps has no circulating time: it says how far it got.
  const std::string ended =
      r[time_key].is_null()
          ? fmt::format("cut by its duration at {:.0f} s with {} to {} of {} laps done", r["cut_at"].get<double>(),
                        r["laps"]["min"].get<int>(), r["laps"]["max"].get<int>(), experiment.circuit.laps)
          : fmt::format("{} {:.0f} s", time_key, r[time_key].get<double>());
  fmt::print("{}: {} {} robots, {}: {}, mean velocity {:.3f} m/s, {} collisions, {} teleports "
             "({:.1f} s wall) -> {}\n",
             experiment.name, config::scenarioName(experiment.run.scenario),
             experiment.robots, control, ended, r["mean_velocity"].get<double>(),
             r["collisions"].get<long long>(), r["teleports"].get<long long>(),
             outcome.wall_time, destination.string());
  return 0;
}

}  // namespace

int runInterruptibly(const RunRequest& request, interrupt::SecondSignal second) {
  interrupt::install(second);
  watchRunLimits(request.limits);
  return runCommand(request);
}

}  // namespace jamlab::app
