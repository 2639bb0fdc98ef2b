#pragma once
// What a scenario adds to the stepping kernel (sim/run.hpp): its SUMO files and session, how
// its vehicles see each other, where they are, when it is done and what it measured. The
// circuit (sim/circuit_scenario.hpp) and the plant (sim/plant_scenario.hpp) are the two;
// a third (an open road, a figure-eight) is one more class. Laws, noise, perturbations,
// sensing delay and the robots' behaviour are the kernel's, the same for every scenario.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "output/trajectory.hpp"
#include "sim/step.hpp"
#include "sumo/session.hpp"

namespace jamlab::sim {

// How far a run has got, for a progress line on a terminal.
struct Progress {
  double time = 0.0;       // s simulated
  double fraction = 0.0;   // of the run done, in [0, 1] (laps driven or products discharged)
  std::string done;        // e.g. "laps 12 of 200", "products 40 of 200"
  double wall_time = 0.0;  // s since the run started
};

// Where a vehicle is, for its trajectory row (the kernel fills the rest).
struct Whereabouts {
  int lap = 0;            // completed laps (the plant: products delivered)
  double s = 0.0;         // m along the loop
  double distance = 0.0;  // m, odometer
  std::string_view edge;  // SUMO's edge it is on
};

class Scenario {
 public:
  virtual ~Scenario() = default;

  // Every vehicle the run may hold (present or not): the size of the step's arrays.
  virtual Eigen::Index vehicles() const = 0;

  // Writes the scenario's SUMO files into `directory` and opens SUMO on them (in sumo-gui with
  // a live view). take_control: SUMO hands every vehicle's speed to jamlab at once (a law
  // drives them all from the start).
  virtual void open(const std::filesystem::path& directory, const sumo::LiveView& live_view, bool take_control) = 0;
  virtual sumo::Session& session() = 0;

  // Reads the state SUMO's last step (or the insertion) brought.
  virtual void sense(const StepContext& step) = 0;
  // The scenario's own events in the state just sensed (the plant's stop arrivals,
  // departures and task assignments).
  virtual void afterStep(const StepContext&) {}
  // The law's view of each present vehicle as sensed now: speed, gap, leader and its speed,
  // destination, and stopped_ahead where the trigger reads it. The kernel then delays what a
  // robot senses of the robot ahead and adds the readings of the leader's mode and braking.
  virtual void observe(StepContext& step) = 0;
  // A present vehicle stands where the scenario holds it on purpose (a station's dwell), so
  // a run whose vehicles all stand still is waiting, not deadlocked.
  virtual bool heldOnPurpose(std::size_t) const { return false; }

  virtual Whereabouts whereabouts(std::size_t vehicle) const = 0;
  // The scenario's goal is reached (every lap driven, every product discharged).
  virtual bool finished(const StepContext& step) const = 0;
  // What is left of the goal, for the error of a run past run.max_time ("a robot still
  // short of its 200 laps").
  virtual std::string shortOfGoal() const = 0;
  virtual Progress progress(const StepContext& step) const = 0;

  // Writes the scenario's own files (the plant's tasks.csv) and closes SUMO.
  virtual void finish(const StepContext& step) = 0;
  virtual nlohmann::ordered_json results(const StepContext& step) const = 0;
  // What a reader of the results must know (dubious results), one sentence each.
  virtual std::vector<std::string> warnings(const StepContext&) const { return {}; }
  // The loop the trajectory's `s` runs along [m], for the jam metrics; none: no jam metrics.
  virtual std::optional<double> loopPerimeter() const { return std::nullopt; }
};

}  // namespace jamlab::sim
