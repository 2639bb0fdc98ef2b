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

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "config/experiment.hpp"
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

// With live_view enabled, SUMO runs in sumo-gui (through libtraci) instead of in-process.
RunOutcome runExperiment(const config::Experiment& experiment, const std::filesystem::path& destination,
                         const StopRequest& stop_requested = {}, const sumo::LiveView& live_view = {},
                         const ProgressReport& progress = {});

}  // namespace jamlab::app
