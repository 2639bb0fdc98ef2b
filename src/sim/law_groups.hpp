#pragma once
// Vehicles driven alike (sim/run.hpp's decide): the whole run without [[fleet]], else one
// group per fleet, each with its law from laws::makeLaw or SUMO's model. A group with a law
// gets the observations of its own vehicles only (gathered; `leader` stays the index among
// all vehicles), and its decisions are scattered back; a group SUMO drives, or a switching
// one before human_until, gets NaN commands. A group's speed is taken from SUMO
// (Session::takeControl, speed mode 0) when its law starts to drive it.

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "config/experiment.hpp"
#include "control/speed_law.hpp"
#include "sim/step.hpp"
#include "sumo/session.hpp"

namespace jamlab::sim {

// Each vehicle's type as its [[fleet]] group (or the experiment) gives it.
struct VehicleTypes {
  Eigen::ArrayXd lengths;        // m
  Eigen::ArrayXd speed_limits;   // m/s
  Eigen::ArrayXd braking_rates;  // m/s²
  Eigen::ArrayXd max_decelerations;  // m/s², robot.max_deceleration (inf: none)
};
VehicleTypes vehicleTypes(const config::Experiment& experiment, Eigen::Index vehicles);

class LawGroups {
 public:
  // `vehicles`: how many the run holds; a fleet's members are indices among them.
  LawGroups(const config::Experiment& experiment, Eigen::Index vehicles);

  // One law drives every vehicle from the start, so SUMO may hand them all over as it opens.
  bool lawDrivesAllFromStart() const;
  bool anyLaw() const;  // some group has a law (now or after human_until)

  // Fills step.decisions for every vehicle: each driving group's law on its vehicles, NaN
  // commands (mode 0, no damper) where SUMO's model drives.
  void decide(StepContext& step, sumo::Session& session);

  bool lawDriven(std::size_t vehicle) const { return law_driven_[vehicle]; }  // by the last decide
  const std::string& groupName(std::size_t vehicle) const { return groups_[group_of_[vehicle]].name; }
  // True when some group's law reads `law` with this trigger (the circuit's stopped_ahead).
  bool anyBuiltin(control::Law law) const;
  // The vehicle's law is the user's (plugin:, python:), not one of jamlab's built-in laws.
  bool userLaw(std::size_t vehicle) const;

  const VehicleTypes& types() const { return types_; }

 private:
  struct Group {
    std::string name;                        // the fleet's; empty without fleets
    std::vector<Eigen::Index> members;       // vehicle indices, increasing
    config::ResolvedLaw control;             // what drives it (after human_until)
    std::unique_ptr<control::SpeedLaw> law;  // nullptr: SUMO's model drives it throughout
    double human_until = 0.0;                // s; SUMO's model drives it before
    bool driving = false;                    // its law drives it now (its speed taken from SUMO)
    control::Observations observations;      // its vehicles' (a part of the run's)
    control::Decisions decisions;
  };

  std::vector<Group> groups_;
  bool fleets_ = false;                // [[fleet]] groups, not the whole run as one
  std::vector<std::size_t> group_of_;  // per vehicle
  std::vector<bool> law_driven_;       // per vehicle
  VehicleTypes types_;
};

}  // namespace jamlab::sim
