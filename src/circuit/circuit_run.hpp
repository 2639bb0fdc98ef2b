#pragma once
// A run of the circuit (IV-B): N robots circulate the loop under one control until every
// robot has completed its laps. Each step reads like a table of contents: decide from the
// sensed state, record it, actuate (command speeds, let SUMO move), sense the new state.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "circuit/loop_tracker.hpp"
#include "circuit/ring.hpp"
#include "config/experiment.hpp"
#include "control/control_law.hpp"
#include "control/robot_behaviour.hpp"
#include "control/speed_law.hpp"
#include "output/trajectory.hpp"
#include "sumo/session.hpp"

namespace jamlab::circuit {

constexpr double kOscillationStep = 0.05;     // of robot.speed_limit
constexpr double kOscillationWarning = 0.05;  // of robot-steps

struct CircuitResults {
  double circulating_time = 0.0;  // s, when the last robot completed its laps
  double mean_velocity = 0.0;     // m/s, all robots' distance / (robots × circulating time)
  double stopped_fraction = 0.0;  // of robot-steps driven below damper.stopped_speed
  long long stop_events = 0;      // a robot coming to a stop
  long long collisions = 0;       // as SUMO reports them, summed over steps
  long long teleports = 0;
  long long steps = 0;
  int min_laps = 0;
  int max_laps = 0;
  // Robot-steps in a step-to-step oscillation: the speed changed by at least
  // kOscillationStep of robot.speed_limit and went back to within a tenth of that change
  // the next step (v, v + d, v, ...), a sign that Δt is too coarse for the law's gains.
  long long oscillating_robot_steps = 0;
  double oscillating_fraction = 0.0;  // of robot-steps
  // Per [[fleet]] group, in declaration order (empty without fleets).
  struct Group {
    std::string name;
    int vehicles = 0;
    double mean_velocity = 0.0;     // m/s, its vehicles' distance / (vehicles × circulating time)
    double stopped_fraction = 0.0;  // of its vehicle-steps
    long long stop_events = 0;
    int min_laps = 0;
    int max_laps = 0;
  };
  std::vector<Group> groups;

  // What a reader of the results must know: a step-to-step oscillation in more than
  // kOscillationWarning of robot-steps.
  std::vector<std::string> warnings(double step_length) const;

  nlohmann::ordered_json toJson() const;
};

class CircuitRun {
 public:
  // Writes the SUMO files into `directory`, starts SUMO (in sumo-gui with a live view) and
  // senses the robots at rest.
  CircuitRun(const config::Experiment& experiment, const std::filesystem::path& directory,
             const sumo::LiveView& live_view = {});

  // One step. Returns false, after recording the final state, once every robot has done
  // its laps or run.duration is reached; throws SimulationError past run.max_time.
  bool advance();
  void run();
  // Flushes the trajectory and closes SUMO.
  void finish();

  double time() const;  // s since the robots were inserted
  const Ring& ring() const { return *ring_; }
  const sumo::Session& session() const { return *session_; }
  const control::Decisions& decisions() const { return decisions_; }
  CircuitResults results() const;

 private:
  void sense();
  void decide();
  void record();
  void actuate();
  bool finished() const;
  bool sensesStoppedAhead() const;  // the law reads the distance to the first stopped robot ahead
  void checkLoopMatchesNet(const std::vector<double>& intended_positions);
  void insertNext();
  void extendRoutes();
  void decideGroups();
  void applyBehaviour(double time);

  // Vehicles driven alike: the whole run without [[fleet]], else one group per fleet. A group
  // with a law gets the observations of its own vehicles only (gathered, then its decisions
  // scattered back) unless it holds every vehicle.
  struct Group {
    std::string name;                          // the fleet's; empty without fleets
    std::vector<Eigen::Index> members;         // vehicle indices, increasing
    config::Experiment settings;               // the experiment as the group sees it
    std::unique_ptr<control::SpeedLaw> law;    // nullptr: SUMO's model drives it throughout
    double human_until = 0.0;                  // s; SUMO's model drives it before
    bool driving = false;                      // its law drives it now (its speed taken from SUMO)
    control::Observations observations;        // its vehicles' (a part of the run's)
    control::Decisions decisions;
  };

  const config::Experiment& experiment_;
  std::vector<Group> groups_;
  std::vector<std::size_t> group_of_;  // per vehicle
  Eigen::ArrayXd lengths_;             // m, per vehicle
  Eigen::ArrayXd speed_limits_;        // m/s, per vehicle
  Eigen::ArrayXd braking_rates_;       // m/s², per vehicle
  std::vector<bool> law_driven_;       // per vehicle: a jamlab law decides it this step
  std::vector<std::pair<Eigen::Index, double>> held_commands_;  // scratch: commands the behaviour must not touch
  std::unique_ptr<sumo::Session> session_;
  std::optional<LoopTracker> loop_;
  std::vector<double> lane_positions_;  // m, as last read
  std::vector<double> speeds_;          // m/s, as last read
  Eigen::ArrayXd positions_;
  std::optional<Ring> ring_;
  control::Observations observations_;
  // Gap and leader speed of the last robot.sensing_delay / Δt + 1 steps, slots written in turn.
  std::vector<Eigen::ArrayXd> sensed_gap_;
  std::vector<Eigen::ArrayXd> sensed_leader_speed_;
  std::vector<Eigen::ArrayXd> sensed_stopped_ahead_;  // only with damper.trigger = stopped_ahead
  std::size_t sensed_steps_ = 0;
  control::Decisions decisions_;
  std::optional<output::TrajectoryWriter> trajectory_;
  std::mt19937_64 noise_source_;
  std::normal_distribution<double> noise_;
  control::RobotBehaviour behaviour_;

  long long steps_ = 0;
  long long collisions_ = 0;
  long long teleports_ = 0;
  long long stopped_robot_steps_ = 0;
  long long stop_events_ = 0;
  long long standstill_steps_ = 0;  // consecutive steps with every robot stopped
  Eigen::ArrayXd speed_change_;      // m/s, each robot's change of speed over the last step
  long long oscillating_robot_steps_ = 0;
  std::vector<long long> stopped_steps_of_;  // per vehicle
  std::vector<long long> stop_events_of_;    // per vehicle
  // The insert placement: per robot, the lap count at which its route is next checked, and
  // its route's length in edges as last handed to SUMO.
  std::vector<int> next_route_check_;
  std::vector<int> route_length_;
};

}  // namespace jamlab::circuit
