#pragma once
// The stepping kernel: the one run loop every scenario runs in. Each step reads like a table of
// contents: observe (the scenario's sensing as the law sees it: delayed, with the readings of
// the leader), decide (the law groups), deliver (the bound on the commands' braking, then
// speed noise, perturbation and the robots' own behaviour), record (a trajectory row per present
// vehicle), actuate (command every speed, let SUMO advance one step), sense (the scenario
// reads the new state), after-step (the scenario's own events). A vehicle not present in
// SUMO (not inserted yet, or gone) is skipped: neutral observations, its command held, no row.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "config/experiment.hpp"
#include "output/trajectory.hpp"
#include "sim/drivers.hpp"
#include "sim/law_groups.hpp"
#include "sim/scenario.hpp"
#include "sim/step.hpp"

namespace jamlab::sim {

class Run {
 public:
  // Makes the laws, then has the scenario write its files into `directory` and open SUMO (in
  // sumo-gui with a live view); the vehicles are then inserted at rest and sensed.
  Run(const config::Experiment& experiment, Scenario& scenario, const std::filesystem::path& directory,
      const sumo::LiveView& live_view = {});

  // One step. Returns false, after recording the final state, once the scenario's goal is
  // reached or run.duration is; throws SimulationError past run.max_time, or once every
  // vehicle has stood still for run.stall_time (a deadlock).
  bool advance() {
    decideStep();
    return completeStep();
  }
  void run();

  // The step in two halves, for a caller that acts between them (app::ExperimentRun, the
  // Python session): decideStep observes and lets the laws decide; completeStep takes every
  // command the rest of its way (the bound on its braking, speed noise, the perturbation,
  // the robots' behaviour), records, actuates and senses, returning as advance() does.
  void decideStep();
  bool completeStep();
  // Between the halves: the caller drives `vehicles` this step at `speeds` [m/s], in place
  // of their law's decision or SUMO's model, as a law's command that shows no mode (mode 0,
  // no damper), and completeStep treats it as it treats a law's: on a vehicle a law drives
  // it gets robot.max_deceleration, the check against robot.braking_rate (as a user law's),
  // the perturbation and the robots' behaviour (speed noise acts in mode 3 only, so not on
  // it); a vehicle SUMO's model drives keeps SUMO's own limits on it, as under the
  // perturbation. InputError for an index out of range, a vehicle not present, or a speed
  // that is not finite and >= 0.
  void command(const std::vector<int>& vehicles, const std::vector<double>& speeds);
  // Flushes the trajectory; the scenario writes its own files and closes SUMO.
  void finish();

  const StepContext& step() const { return step_; }
  // What a reader of the results must know that the kernel saw (DecelerationBound).
  std::vector<std::string> warnings() const { return deceleration_.warnings(); }
  double time() const { return step_.time(); }
  const std::vector<bool>& present() const { return present_; }  // per vehicle, this step
  const LawGroups& groups() const { return groups_; }

 private:
  void observe();
  void decide();
  void deliver();
  void record();
  void actuate();

  const config::Experiment& experiment_;
  Scenario& scenario_;
  StepContext step_;
  LawGroups groups_;
  SensingDelay sensing_delay_;
  LeaderReadings leader_readings_;
  DecelerationBound deceleration_;
  SpeedNoise noise_;
  Perturbation perturbation_;
  Behaviour behaviour_;
  std::vector<bool> present_;    // per vehicle, this step
  std::vector<bool> commanded_;  // per vehicle: command() drove it this step
  std::optional<output::TrajectoryWriter> trajectory_;
  long long standstill_steps_ = 0;  // consecutive steps with every present vehicle standing still
};

}  // namespace jamlab::sim
