#include "app/run_experiment.hpp"

#include <fmt/format.h>

#include "analysis/jam_metrics.hpp"
#include "common/crash_report.hpp"
#include "output/summary.hpp"
#include "scenario/sumo_files.hpp"
#include "sim/scenarios.hpp"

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
    const analysis::JamParameters jam{experiment.jam, *perimeter};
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

void checkDestination(const fs::path& destination, std::string_view given_by) {
  if (fs::absolute(destination).string().find(':') != std::string::npos) {
    throw InputError(fmt::format("{} {}: SUMO reads a ':' in a file name as host:port; choose a directory without one",
                                 given_by, destination.string()));
  }
}

ExperimentRun::ExperimentRun(const config::Experiment& experiment, const fs::path& destination,
                             const sumo::LiveView& live_view)
    : started_(std::chrono::steady_clock::now()),
      experiment_(experiment),
      live_view_(live_view.enabled),
      directory_(destination),
      in_progress_(std::in_place, lawsInUse(experiment), directory_.path()),
      scenario_(sim::makeScenario(experiment)) {
  outcome_.warnings = config::ineffectiveSettings(experiment);
  sumo::LiveView view = live_view;
  if (view.enabled) {
    view.view_settings = directory_.path() / "sumo-gui.view.xml";
    scenario::writeGuiSettings(view.view_settings, experiment);
  }
  try {
    run_.emplace(experiment, *scenario_, directory_.path(), view);
    crash::reachedTime(run_->time());
  } catch (const SimulationError& error) {
    fail(error);
  }
}

ExperimentRun::~ExperimentRun() = default;

void ExperimentRun::fail(const SimulationError& error) {
  outcome_.error = error.what();
  ended_ = true;
  if (run_) {
    finishAfterFailure(*run_);
    outcome_.results = scenarioResults(*scenario_, *run_, experiment_, directory_.path(), false);
  }
}

bool ExperimentRun::decideStep() {
  if (ended_) return false;
  try {
    run_->decideStep();
    return true;
  } catch (const SimulationError& error) {
    fail(error);
    return false;
  }
}

bool ExperimentRun::completeStep() {
  if (ended_) return false;
  try {
    const bool going_on = run_->completeStep();
    crash::reachedTime(run_->time());
    if (going_on) return true;
    ended_ = true;
    run_->finish();
    outcome_.results = scenarioResults(*scenario_, *run_, experiment_, directory_.path(), true);
    outcome_.error = disallowedEvents(experiment_.run, {outcome_.results["collisions"].get<long long>(),
                                                       outcome_.results["teleports"].get<long long>()});
  } catch (const SimulationError& error) {
    fail(error);
  }
  return false;
}

RunOutcome ExperimentRun::finish() {
  if (run_) {
    for (std::string& warning : run_->warnings()) outcome_.warnings.push_back(std::move(warning));
    for (std::string& warning : scenario_->warnings(run_->step())) outcome_.warnings.push_back(std::move(warning));
  }
  outcome_.status = outcome_.error.empty() ? RunStatus::completed : RunStatus::failed;
  outcome_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  output::writeSummary(directory_.path(), output::runSummary(experiment_, sumo::version(),
                                                             live_view_ ? "libtraci/sumo-gui" : "libsumo",
                                                             resultsJson(outcome_)));
  in_progress_.reset();
  directory_.commit();
  outcome_.directory = directory_.finalPath();
  return outcome_;
}

RunOutcome ExperimentRun::interrupt() {
  outcome_.status = RunStatus::interrupted;
  if (run_) outcome_.results = scenario_->results(run_->step());
  return outcome_;
}

RunOutcome runExperiment(const config::Experiment& experiment, const fs::path& destination,
                         const StopRequest& stop_requested, const sumo::LiveView& live_view,
                         const ProgressReport& progress) {
  const auto started = std::chrono::steady_clock::now();
  ExperimentRun run(experiment, destination, live_view);
  auto last_report = std::chrono::steady_clock::time_point{};
  while (run.advance()) {
    if (progress) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report >= std::chrono::duration<double>(kProgressInterval)) {
        last_report = now;
        Progress report = run.scenario().progress(run.run().step());
        report.wall_time = std::chrono::duration<double>(now - started).count();
        progress(report);
      }
    }
    // The scenario's destructor closes SUMO, then the directory's removes the partial files.
    if (stop_requested && stop_requested()) return run.interrupt();
  }
  return run.finish();
}

}  // namespace jamlab::app
