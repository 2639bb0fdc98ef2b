#include "app/run_experiment.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "common/errors.hpp"
#include "output/run_directory.hpp"
#include "output/summary.hpp"
#include "sumo/session.hpp"

namespace jamlab::app {
namespace {

namespace fs = std::filesystem;

// Flushes the trajectory and closes SUMO after a failure; a second error while doing so
// is dropped, since the first one is what the summary reports.
void finishAfterFailure(circuit::CircuitRun& run) {
  try {
    run.finish();
  } catch (const SimulationError&) {
  }
}

nlohmann::ordered_json resultsJson(const RunOutcome& outcome, bool have_results) {
  nlohmann::ordered_json json;
  json["status"] = outcome.status == RunStatus::completed ? "completed" : "failed";
  if (!outcome.error.empty()) json["error"] = outcome.error;
  if (have_results) json.update(outcome.results.toJson());
  json["wall_time"] = outcome.wall_time;
  return json;
}

}  // namespace

std::string disallowedEvents(const config::RunSettings& settings, const circuit::CircuitResults& results) {
  if (results.collisions > 0 && !settings.allow_collisions) {
    return fmt::format("{} collision{}, and allow_collisions is false", results.collisions, results.collisions == 1 ? "" : "s");
  }
  if (results.teleports > 0 && !settings.allow_teleports) {
    return fmt::format("{} teleport{}, and allow_teleports is false", results.teleports, results.teleports == 1 ? "" : "s");
  }
  return {};
}

RunOutcome runExperiment(const config::Experiment& experiment, const fs::path& destination,
                         const StopRequest& stop_requested) {
  const auto started = std::chrono::steady_clock::now();
  RunOutcome outcome;
  output::RunDirectory directory(destination);
  std::optional<circuit::CircuitRun> run;
  try {
    run.emplace(experiment, directory.path());
    while (run->advance()) {
      if (stop_requested && stop_requested()) {
        outcome.status = RunStatus::interrupted;
        outcome.results = run->results();
        return outcome;  // run's destructor closes SUMO, then directory's removes the partial files
      }
    }
    run->finish();
    outcome.results = run->results();
    outcome.error = disallowedEvents(experiment.run, outcome.results);
  } catch (const SimulationError& error) {
    outcome.error = error.what();
    if (run) {
      finishAfterFailure(*run);
      outcome.results = run->results();
    }
  }
  outcome.status = outcome.error.empty() ? RunStatus::completed : RunStatus::failed;
  outcome.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  output::writeJson(directory.path() / "summary.json",
                    output::runSummary(experiment, sumo::Session::version(), resultsJson(outcome, run.has_value())));
  directory.commit();
  outcome.directory = directory.finalPath();
  return outcome;
}

}  // namespace jamlab::app
