#pragma once
// One experiment run (any scenario) into its run directory, with every way it can end
// decided here:
//   completed    summary.json says "completed"; the directory is committed.
//   failed       SUMO failed mid-run, max_time passed, or a collision or teleport
//                happened that the experiment does not allow: the directory is still
//                committed, summary.json says "failed" with the error and the results so
//                far, and trajectories.csv ends on the last complete step.
//   interrupted  `stop_requested` said so between two steps: SUMO is closed and the
//                partial directory removed, so an earlier run at the same path survives.
// Bad input (InputError) propagates and leaves no directory either.

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "output/run_directory.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "sumo/session.hpp"

namespace jamlab::app {

enum class RunStatus { completed, failed, interrupted };

struct RunOutcome {
  RunStatus status = RunStatus::completed;
  std::string error;                // why it failed; empty otherwise
  std::filesystem::path directory;  // the committed run directory; empty when interrupted
  nlohmann::ordered_json results;   // the scenario's results (so far, for a failed or interrupted run)
  std::vector<std::string> warnings;  // settings without effect, dubious results; also in summary.json
  double wall_time = 0.0;           // s
};

// Asked after every step; true stops the run as interrupted.
using StopRequest = std::function<bool()>;

// How far a run has got, for a progress line on a terminal (each scenario says how far it is).
using Progress = sim::Progress;

// Called after the first step and then at most every kProgressInterval of wall time.
using ProgressReport = std::function<void(const Progress&)>;
inline constexpr double kProgressInterval = 0.5;  // s

// Collisions and teleports, as every scenario counts them.
struct SafetyEvents {
  long long collisions = 0;
  long long teleports = 0;
};

// Why a run that reached its end still counts as failed: collisions or teleports the
// experiment does not allow. Empty if none.
std::string disallowedEvents(const config::RunSettings& settings, const SafetyEvents& events);

// InputError unless SUMO can write into `destination`: SUMO reads a ':' in a file name as
// host:port. `given_by` names the option that gave it ("--out").
void checkDestination(const std::filesystem::path& destination, std::string_view given_by);

// One run held open between its steps, for a caller that acts between them (the Python
// module's Session); runExperiment drives one to its end. Each step comes in the kernel's two
// halves (sim::Run::decideStep, completeStep), so between them run().step() holds the
// observations and the laws' decisions, and run().command may replace some before
// completeStep takes them all the rest of the way to SUMO.
class ExperimentRun {
 public:
  // Starts `<destination>.partial`, makes the scenario and the run and opens SUMO; InputError
  // for bad input (no directory left). A SimulationError while starting ends the run as failed.
  // With live_view enabled, SUMO runs in sumo-gui (through libtraci) instead of in-process.
  ExperimentRun(const config::Experiment& experiment, const std::filesystem::path& destination,
                const sumo::LiveView& live_view = {});
  ~ExperimentRun();  // unfinished: SUMO is closed, then the partial directory removed
  ExperimentRun(const ExperimentRun&) = delete;
  ExperimentRun& operator=(const ExperimentRun&) = delete;

  // The first half of a step; false if it failed (the run has then ended).
  bool decideStep();
  // The second half; false once the run has ended (its goal or duration reached, or failed).
  bool completeStep();
  bool advance() { return decideStep() && completeStep(); }
  bool ended() const { return ended_; }

  sim::Run& run() { return *run_; }  // once started (not failed while starting)
  bool started() const { return run_.has_value(); }
  const sim::Scenario& scenario() const { return *scenario_; }

  // Once ended: the results, summary.json written and the directory committed.
  RunOutcome finish();
  // Before the end: the results so far; nothing is committed, and the destructor removes
  // the partial directory.
  RunOutcome interrupt();

 private:
  void fail(const SimulationError& error);

  std::chrono::steady_clock::time_point started_;
  const config::Experiment& experiment_;
  bool live_view_ = false;
  RunOutcome outcome_;
  output::RunDirectory directory_;
  // What a fatal signal reports until the directory is committed (common/crash_report.hpp).
  std::optional<crash::RunInProgress> in_progress_;
  // Declared after the directory, so that SUMO is closed before the partial files are removed.
  std::unique_ptr<sim::Scenario> scenario_;
  std::optional<sim::Run> run_;
  bool ended_ = false;
};

// With live_view enabled, SUMO runs in sumo-gui (through libtraci) instead of in-process.
RunOutcome runExperiment(const config::Experiment& experiment, const std::filesystem::path& destination,
                         const StopRequest& stop_requested = {}, const sumo::LiveView& live_view = {},
                         const ProgressReport& progress = {});

}  // namespace jamlab::app
