#include "sim/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/errors.hpp"
#include "common/format_time.hpp"

namespace jamlab::sim {
namespace {

constexpr double kTimeTolerance = 1e-9;  // s, for the trajectory window

// Where a robot reads its leader's stopped-ahead distance: only ACC (I) with that trigger.
bool readsStoppedAhead(const config::Experiment& e, const LawGroups& groups) {
  return e.control.trigger == control::DamperTrigger::stopped_ahead && groups.anyBuiltin(control::Law::acc1);
}

}  // namespace

Run::Run(const config::Experiment& experiment, Scenario& scenario, const std::filesystem::path& directory,
         const sumo::LiveView& live_view)
    : experiment_(experiment),
      scenario_(scenario),
      groups_(experiment, scenario.vehicles()),
      sensing_delay_(experiment.robot.sensing_delay, experiment.run.step_length, readsStoppedAhead(experiment, groups_)),
      leader_readings_(experiment.control.trigger),
      deceleration_(groups_.types()),
      noise_(experiment.noise.sigma, experiment.run.seed),
      perturbation_(experiment.perturbation),
      behaviour_(experiment, scenario.vehicles()),
      present_(static_cast<std::size_t>(scenario.vehicles()), true),
      commanded_(present_.size(), false) {
  step_.step_length = experiment.run.step_length;
  step_.observations.resize(scenario.vehicles());
  scenario_.open(directory, live_view, groups_.lawDrivesAllFromStart());
  if (experiment.output.trajectory) trajectory_.emplace(directory / "trajectories.csv", !experiment.fleets.empty());
  scenario_.sense(step_);
}

void Run::decideStep() {
  observe();
  decide();
}

void Run::command(const std::vector<int>& vehicles, const std::vector<double>& speeds) {
  if (vehicles.size() != speeds.size()) {
    throw InputError(fmt::format("{} vehicles but {} speeds", vehicles.size(), speeds.size()));
  }
  control::Decisions& d = step_.decisions;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const int vehicle = vehicles[k];
    if (vehicle < 0 || static_cast<std::size_t>(vehicle) >= present_.size()) {
      throw InputError(fmt::format("vehicle {}: the run holds vehicles 0 to {}", vehicle, present_.size() - 1));
    }
    if (!present_[static_cast<std::size_t>(vehicle)]) {
      throw InputError(fmt::format("vehicle {} is not on the road at t = {} s", vehicle, formatNumber(time())));
    }
    if (!std::isfinite(speeds[k]) || speeds[k] < 0.0) {
      throw InputError(fmt::format("vehicle {}: speed {} is not a finite speed >= 0 m/s", vehicle, speeds[k]));
    }
    d.command[vehicle] = speeds[k];
    d.mode[vehicle] = 0;
    d.damper[vehicle] = -1;
    d.stickiness[vehicle] = 0.0;
    commanded_[static_cast<std::size_t>(vehicle)] = true;
  }
}

bool Run::completeStep() {
  deliver();
  record();
  const double t = time();
  const auto& run = experiment_.run;
  if (scenario_.finished(step_) || t >= run.duration) return false;
  if (t >= run.max_time) {
    throw SimulationError(fmt::format("max_time = {} s reached with {}", run.max_time, scenario_.shortOfGoal()));
  }
  if (static_cast<double>(standstill_steps_) * run.step_length >= run.stall_time) {
    throw SimulationError(
        fmt::format("every robot has stood still for stall_time = {} s (a deadlock) at t = {} s", run.stall_time, formatNumber(t)));
  }
  actuate();
  scenario_.sense(step_);
  scenario_.afterStep(step_);
  return true;
}

void Run::run() {
  while (advance()) {
  }
}

void Run::finish() {
  if (trajectory_) trajectory_->close();
  scenario_.finish(step_);
}

void Run::observe() {
  control::Observations& o = step_.observations;
  const sumo::Session& session = scenario_.session();
  for (std::size_t i = 0; i < present_.size(); ++i) present_[i] = session.active(i);
  leader_readings_.remember(o);
  scenario_.observe(step_);
  const double stopped = experiment_.control.stopped_speed;
  bool all_standing = true;
  for (std::size_t i = 0; i < present_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!present_[i]) {
      o.speed[k] = 0.0;
      o.gap[k] = control::kNoLeader;
      o.leader_speed[k] = 0.0;
      o.leader[k] = -1;
      o.destination[k] = 0.0;
      continue;
    }
    all_standing = all_standing && o.speed[k] < stopped && !scenario_.heldOnPurpose(i);
  }
  standstill_steps_ = step_.steps > 0 && all_standing ? standstill_steps_ + 1 : 0;
  sensing_delay_.apply(o);
  leader_readings_.apply(step_.decisions, o);
  o.time = time();
  o.step_length = step_.step_length;
}

void Run::decide() { groups_.decide(step_, scenario_.session()); }

// After the laws and any command(), so that a command from either takes the same way.
void Run::deliver() {
  deceleration_.apply(groups_, present_, commanded_, step_);
  noise_.apply(groups_, present_, step_.decisions);
  perturbation_.apply(groups_, present_, step_);
  behaviour_.apply(groups_, present_, step_);
  std::fill(commanded_.begin(), commanded_.end(), false);
}

void Run::record() {
  if (!trajectory_) return;
  const double t = time();
  const auto& window = experiment_.output;
  if (t < window.trajectory_from - kTimeTolerance || t > window.trajectory_until + kTimeTolerance) return;
  const control::Observations& o = step_.observations;
  const control::Decisions& d = step_.decisions;
  const sumo::Session& session = scenario_.session();
  for (std::size_t vehicle = 0; vehicle < present_.size(); ++vehicle) {
    if (!present_[vehicle]) continue;
    const auto i = static_cast<Eigen::Index>(vehicle);
    const Whereabouts where = scenario_.whereabouts(vehicle);
    const sumo::RobotDetail detail = session.detail(vehicle);
    output::TrajectoryRow row;
    row.time = t;
    row.robot = static_cast<int>(vehicle);
    row.lap = where.lap;
    row.s = where.s;
    row.distance = where.distance;
    row.x = detail.x;
    row.y = detail.y;
    row.edge = where.edge;
    row.speed = o.speed[i];
    row.accel = detail.acceleration;
    row.mode = d.mode[i];
    row.damper = d.damper[i] < 0 ? std::string_view{} : control::damperName(static_cast<control::Damper>(d.damper[i]));
    row.stickiness = d.stickiness[i];
    row.gap = o.gap[i];
    row.leader = o.leader[i];
    row.leader_speed = o.leader_speed[i];
    row.command = d.command[i];
    row.group = groups_.groupName(vehicle);
    trajectory_->write(row);
  }
}

void Run::actuate() {
  sumo::Session& session = scenario_.session();
  session.command(step_.decisions.command.data());  // under SUMO's models, only a perturbation sends anything
  session.step();
  ++step_.steps;
  step_.collisions += session.collisions();
  step_.teleports += session.teleports();
}

}  // namespace jamlab::sim
