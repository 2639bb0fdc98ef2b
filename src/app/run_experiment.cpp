#include "app/run_experiment.hpp"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

#include "analysis/jam_metrics.hpp"
#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "output/run_directory.hpp"
#include "output/summary.hpp"
#include "scenario/sumo_files.hpp"
#include "sim/run.hpp"
#include "sim/scenarios.hpp"
#include "sumo/session.hpp"

namespace jamlab::app {
namespace {

namespace fs = std::filesystem;

// Flushes the trajectory and closes SUMO after a failure; a second error while doing so
// is dropped, since the first one is what the summary reports.
void finishAfterFailure(sim::Run& run) {
  try {
    run.finish();
  } catch (const SimulationError&) {
  }
}

nlohmann::ordered_json resultsJson(const RunOutcome& outcome) {
  nlohmann::ordered_json json;
  json["status"] = outcome.status == RunStatus::completed ? "completed" : "failed";
  if (!outcome.error.empty()) json["error"] = outcome.error;
  if (outcome.results.is_object()) {
    for (const auto& [key, value] : outcome.results.items()) {
      if (key != "status") json[key] = value;
    }
  }
  json["warnings"] = outcome.warnings;
  json["wall_time"] = outcome.wall_time;
  return json;
}

// The scenario's results, with the jam metrics of its (complete) trajectory where its
// vehicles drive a loop.
nlohmann::ordered_json scenarioResults(const sim::Scenario& scenario, const sim::Run& run,
                                       const config::Experiment& experiment, const fs::path& directory, bool finished) {
  nlohmann::ordered_json results = scenario.results(run.step());
  const std::optional<double> perimeter = scenario.loopPerimeter();
  if (finished && experiment.output.trajectory && perimeter) {
    analysis::JamParameters jam = experiment.jam;
    jam.perimeter = *perimeter;
    const analysis::Trajectory trajectory = analysis::readTrajectory(directory / "trajectories.csv");
    results["jam_metrics"] = analysis::toJson(analysis::analyze(trajectory, jam));
    for (const auto& [group, metrics] : analysis::analyzeGroups(trajectory, jam)) {
      results["jam_metrics"]["groups"][group] = analysis::toJson(metrics);
    }
  }
  return results;
}

// The laws a crash report names: "plugin:/abs/law.so"; with fleets each fleet's,
// "plugin:/abs/law.so (fleet av), sumo:IDM (fleet human)".
std::string lawsInUse(const config::Experiment& experiment) {
  if (experiment.fleets.empty()) return experiment.run.control.name();
  std::string laws;
  for (const config::FleetSettings& fleet : experiment.fleets) {
    laws += fmt::format("{}{} (fleet {})", laws.empty() ? "" : ", ", fleet.control.name(), fleet.name);
  }
  return laws;
}

}  // namespace

std::string disallowedEvents(const config::RunSettings& settings, const SafetyEvents& events) {
  if (events.collisions > 0 && !settings.allow_collisions) {
    return fmt::format("{} collision{}, and allow_collisions is false", events.collisions, events.collisions == 1 ? "" : "s");
  }
  if (events.teleports > 0 && !settings.allow_teleports) {
    return fmt::format("{} teleport{}, and allow_teleports is false", events.teleports, events.teleports == 1 ? "" : "s");
  }
  return {};
}

RunOutcome runExperiment(const config::Experiment& experiment, const fs::path& destination,
                         const StopRequest& stop_requested, const sumo::LiveView& live_view,
                         const ProgressReport& progress) {
  const auto started = std::chrono::steady_clock::now();
  RunOutcome outcome;
  outcome.warnings = config::ineffectiveSettings(experiment);
  output::RunDirectory directory(destination);
  // What a fatal signal reports until the directory is committed (common/crash_report.hpp).
  std::optional<crash::RunInProgress> in_progress(std::in_place, lawsInUse(experiment), directory.path());
  // Declared after the directory, so that SUMO is closed before the partial files are removed.
  const std::unique_ptr<sim::Scenario> scenario = sim::makeScenario(experiment);
  std::optional<sim::Run> run;
  sumo::LiveView view = live_view;
  if (view.enabled) {
    view.view_settings = directory.path() / "sumo-gui.view.xml";
    scenario::writeGuiSettings(view.view_settings, experiment);
  }
  try {
    run.emplace(experiment, *scenario, directory.path(), view);
    crash::reachedTime(run->time());
    auto last_report = std::chrono::steady_clock::time_point{};
    while (run->advance()) {
      crash::reachedTime(run->time());
      if (progress) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_report >= std::chrono::duration<double>(kProgressInterval)) {
          last_report = now;
          Progress report = scenario->progress(run->step());
          report.wall_time = std::chrono::duration<double>(now - started).count();
          progress(report);
        }
      }
      if (stop_requested && stop_requested()) {
        outcome.status = RunStatus::interrupted;
        outcome.results = scenario->results(run->step());
        return outcome;  // the scenario's destructor closes SUMO, then the directory's removes the partial files
      }
    }
    run->finish();
    outcome.results = scenarioResults(*scenario, *run, experiment, directory.path(), true);
    outcome.error = disallowedEvents(experiment.run, {outcome.results["collisions"].get<long long>(),
                                                      outcome.results["teleports"].get<long long>()});
  } catch (const SimulationError& error) {
    outcome.error = error.what();
    if (run) {
      finishAfterFailure(*run);
      outcome.results = scenarioResults(*scenario, *run, experiment, directory.path(), false);
    }
  }
  if (run) {
    for (std::string& warning : scenario->warnings(run->step())) outcome.warnings.push_back(std::move(warning));
  }
  outcome.status = outcome.error.empty() ? RunStatus::completed : RunStatus::failed;
  outcome.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  output::writeSummary(directory.path(), output::runSummary(experiment, sumo::version(),
                                                           live_view.enabled ? "libtraci/sumo-gui" : "libsumo",
                                                           resultsJson(outcome)));
  in_progress.reset();
  directory.commit();
  outcome.directory = directory.finalPath();
  return outcome;
}

}  // namespace jamlab::app
