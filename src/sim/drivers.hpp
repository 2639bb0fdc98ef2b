#pragma once
// What the kernel (sim/run.hpp) does to every scenario's step besides the laws: the delay of
// what a robot senses of the robot ahead, the readings of the leader's mode and braking, the
// speed noise, the perturbation and the robots' own behaviour. Each holds its state across
// steps; with its settings off each leaves the step as it found it and draws no random number.

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "config/experiment.hpp"
#include "control/robot_behaviour.hpp"
#include "sim/law_groups.hpp"
#include "sim/step.hpp"

namespace jamlab::sim {

// What a robot senses of the robot ahead, its gap and its speed (and the path distance to the
// first stopped robot ahead, where the trigger reads it), is robot.sensing_delay old: the
// start state until then. The last delay / Δt + 1 readings sit in preallocated slots,
// written in turn, the oldest read.
class SensingDelay {
 public:
  SensingDelay(double delay, double step_length, bool stopped_ahead);
  // Takes the fresh readings of `observations` and puts the delayed ones in their place.
  void apply(control::Observations& observations);

 private:
  std::size_t slots_;
  bool stopped_ahead_;
  std::vector<Eigen::ArrayXd> gap_;
  std::vector<Eigen::ArrayXd> leader_speed_;
  std::vector<Eigen::ArrayXd> stopped_ahead_readings_;
  std::size_t readings_ = 0;
};

// What a robot reads of its leader besides gap and speed: the leader's mode at its last
// decision (damper.trigger = congested_leader) and how much the leader's speed fell since the
// last step (braking_leader), 0 where there is no leader, or a new one, or no last step.
class LeaderReadings {
 public:
  explicit LeaderReadings(control::DamperTrigger trigger) : trigger_(trigger) {}
  // Before the scenario observes: what the robots saw of their leaders last step.
  void remember(const control::Observations& observations);
  void apply(const control::Decisions& last_decisions, control::Observations& observations);

 private:
  control::DamperTrigger trigger_;
  Eigen::ArrayXi leader_;  // last step's; empty before the first
  Eigen::ArrayXd leader_speed_;
};

// What a user's law asks of a vehicle's brakes, speed − command per Δt, checked against the
// vehicle's robot.braking_rate: SUMO drives a law's command as given (speed mode 0), so a law
// switched in at speed (a fleet's human_until) or with gains too high for Δt brakes harder
// than the vehicle can, and the run says so (warnings). The built-in laws are the paper's
// equations as they are (ACC (II) commands 0.4 m/s² against b = 0.2 behind the braked
// robot of the literal acc2-6-braked run): not checked, so that their outputs stay as they
// were. Where robot.max_deceleration is set, every law's command is first raised to
// speed − max_deceleration · Δt. Only the laws' commands (and those a caller gave in their
// place, Run::command, checked as a user law's): never a vehicle SUMO drives, nor what
// noise, perturbation and behaviour add later.
class DecelerationBound {
 public:
  explicit DecelerationBound(const VehicleTypes& types) : types_(types) {}
  // `commanded`: per vehicle, a caller's command stands in place of its law's this step.
  void apply(const LawGroups& groups, const std::vector<bool>& present, const std::vector<bool>& commanded,
             StepContext& step);
  std::vector<std::string> warnings() const;  // one sentence, or none

 private:
  const VehicleTypes& types_;
  long long over_steps_ = 0;  // vehicle-steps with a command beyond the braking rate
  double strongest_ = 0.0;    // m/s², the strongest such deceleration
  Eigen::Index strongest_vehicle_ = -1;
  double strongest_time_ = 0.0;  // s
};

// Gaussian noise on the commanded speed in free driving (mode 3), never in modes 1 and 2, so
// noise cannot defeat the safety layer; drawn for every vehicle, so the stream never depends
// on modes, from run.seed.
class SpeedNoise {
 public:
  SpeedNoise(double sigma, std::uint64_t seed);
  void apply(const LawGroups& groups, const std::vector<bool>& present, control::Decisions& decisions);

 private:
  double sigma_;
  std::mt19937_64 source_;
  std::normal_distribution<double> noise_;
};

// Brakes one robot at its b for a while, overriding its control (a law's or SUMO's model), to
// seed a jam.
class Perturbation {
 public:
  explicit Perturbation(const config::PerturbationSettings& settings) : settings_(settings) {}
  void apply(const LawGroups& groups, const std::vector<bool>& present, StepContext& step) const;

 private:
  config::PerturbationSettings settings_;
};

// The robots' own behaviour (control::RobotBehaviour) on the commands of the vehicles a law
// drives: a vehicle SUMO drives, or one not present, keeps its command.
class Behaviour {
 public:
  Behaviour(const config::Experiment& experiment, Eigen::Index vehicles);
  void apply(const LawGroups& groups, const std::vector<bool>& present, StepContext& step);

 private:
  control::RobotBehaviour behaviour_;
  std::vector<std::pair<Eigen::Index, double>> held_;  // scratch: commands the behaviour must not touch
};

}  // namespace jamlab::sim
