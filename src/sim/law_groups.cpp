#include "sim/law_groups.hpp"

#include <algorithm>
#include <limits>

#include "config/law_contexts.hpp"
#include "laws/make_law.hpp"

namespace jamlab::sim {
namespace {

// A group's part of the run's observations: its vehicles' rows, in its order.
void gather(const control::Observations& all, const std::vector<Eigen::Index>& members, control::Observations& part) {
  const auto m = static_cast<Eigen::Index>(members.size());
  if (part.speed.size() != m) part.resize(m);
  part.time = all.time;
  part.step_length = all.step_length;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index i = members[static_cast<std::size_t>(k)];
    part.speed[k] = all.speed[i];
    part.gap[k] = all.gap[i];
    part.leader_speed[k] = all.leader_speed[i];
    part.leader[k] = all.leader[i];  // an index among all the run's vehicles, as the law is told
    part.destination[k] = all.destination[i];
    part.stopped_ahead[k] = all.stopped_ahead[i];
    part.leader_mode[k] = all.leader_mode[i];
    part.leader_speed_drop[k] = all.leader_speed_drop[i];
  }
}

void scatter(const control::Decisions& part, const std::vector<Eigen::Index>& members, control::Decisions& all) {
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Eigen::Index i = members[k];
    const auto from = static_cast<Eigen::Index>(k);
    all.command[i] = part.command[from];
    all.mode[i] = part.mode[from];
    all.damper[i] = part.damper[from];
    all.stickiness[i] = part.stickiness[from];
  }
}

}  // namespace

VehicleTypes vehicleTypes(const config::Experiment& experiment, Eigen::Index vehicles) {
  VehicleTypes types;
  types.lengths.setConstant(vehicles, experiment.robot.length);
  types.speed_limits.setConstant(vehicles, experiment.control.speed_limit);
  types.braking_rates.setConstant(vehicles, experiment.control.braking_rate);
  types.max_decelerations.setConstant(vehicles, experiment.robot.max_deceleration);
  for (std::size_t k = 0; k < experiment.fleets.size(); ++k) {
    const config::FleetSettings& fleet = experiment.fleets[k];
    for (int i : experiment.fleet_members[k]) {
      types.lengths[i] = fleet.robot.length;
      types.speed_limits[i] = fleet.parameters.speed_limit;
      types.braking_rates[i] = fleet.parameters.braking_rate;
      types.max_decelerations[i] = fleet.robot.max_deceleration;
    }
  }
  return types;
}

LawGroups::LawGroups(const config::Experiment& experiment, Eigen::Index vehicles) {
  const auto n = static_cast<std::size_t>(vehicles);
  fleets_ = !experiment.fleets.empty();
  group_of_.assign(n, 0);
  law_driven_.assign(n, false);
  types_ = vehicleTypes(experiment, vehicles);
  groups_.reserve(std::max<std::size_t>(1, experiment.fleets.size()));
  if (experiment.fleets.empty()) {
    Group& all = groups_.emplace_back();
    for (Eigen::Index i = 0; i < vehicles; ++i) all.members.push_back(i);
    all.control = experiment.law;
    all.law = laws::makeLaw(all.control, config::lawContext(experiment));
    all.driving = all.law != nullptr;  // SUMO hands every vehicle over when it opens (lawDrivesAllFromStart)
  }
  for (std::size_t k = 0; k < experiment.fleets.size(); ++k) {
    const config::FleetSettings& fleet = experiment.fleets[k];
    Group& group = groups_.emplace_back();
    group.name = fleet.name;
    group.control = experiment.fleet_laws[k];
    group.law = laws::makeFleetLaw(group.control, config::lawContext(experiment, fleet), fleet.name);
    group.human_until = fleet.human_until;
    for (int i : experiment.fleet_members[k]) {
      group.members.push_back(i);
      group_of_[static_cast<std::size_t>(i)] = groups_.size() - 1;
    }
  }
}

// Without fleets the one group's law drives from the start; fleets are each taken over when
// their law starts to drive them.
bool LawGroups::lawDrivesAllFromStart() const { return !fleets_ && groups_.front().law != nullptr; }

bool LawGroups::anyLaw() const {
  return std::any_of(groups_.begin(), groups_.end(), [](const Group& g) { return g.law != nullptr; });
}

bool LawGroups::anyBuiltin(control::Law law) const {
  return std::any_of(groups_.begin(), groups_.end(), [&](const Group& g) {
    const config::LawChoice& control = g.control;
    return control.kind == config::LawChoice::Kind::builtin && control.law == law;
  });
}

bool LawGroups::userLaw(std::size_t vehicle) const {
  return groups_[group_of_[vehicle]].control.userLaw();
}

void LawGroups::decide(StepContext& step, sumo::Session& session) {
  control::Decisions& decisions = step.decisions;
  const Eigen::Index n = step.observations.speed.size();
  if (decisions.command.size() != n) decisions.resize(n);
  for (Group& g : groups_) {
    const bool drives = g.law != nullptr && step.time() >= g.human_until;
    if (drives && !g.driving) {
      for (Eigen::Index i : g.members) session.takeControl(static_cast<std::size_t>(i));
      g.driving = true;
    }
    for (Eigen::Index i : g.members) law_driven_[static_cast<std::size_t>(i)] = drives;
    if (!drives) {
      // SUMO's model decides inside SUMO's step: nothing to command (NaN leaves the vehicle to
      // it), no mode or damper; only the perturbation takes a vehicle over for a while.
      for (Eigen::Index i : g.members) {
        decisions.command[i] = std::numeric_limits<double>::quiet_NaN();
        decisions.mode[i] = 0;
        decisions.damper[i] = -1;
        decisions.stickiness[i] = 0.0;
      }
    } else if (static_cast<Eigen::Index>(g.members.size()) == n) {
      control::decideWith(*g.law, step.observations, decisions);
    } else {
      gather(step.observations, g.members, g.observations);
      control::decideWith(*g.law, g.observations, g.decisions, g.members);
      scatter(g.decisions, g.members, decisions);
    }
  }
}

}  // namespace jamlab::sim
