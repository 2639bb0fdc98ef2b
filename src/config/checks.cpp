// The checks across keys, each naming where the deciding key was set (KeyFailure), and what
// they resolve on the way: the circuit's loop (resolve.cpp), the fleets' members and the
// robot count (fleets.cpp).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <system_error>

#include "common/errors.hpp"
#include "config/key_table.hpp"
#include "config/loading.hpp"
#include "plant/geometry.hpp"

namespace jamlab::config {
namespace fs = std::filesystem;

bool byOverride(std::string_view where) { return where.find(" (--set ") != std::string_view::npos; }

LawOverrides lawOverrides(const Origins& origins, std::string_view prefix) {
  const std::string control_key = std::string(prefix) + "control";
  const std::string law_prefix = std::string(prefix) + std::string(kLawParameterPrefix);
  const auto control_at = origins.find(control_key);
  LawOverrides overrides;
  overrides.control = control_at != origins.end() && byOverride(control_at->second);
  overrides.law = std::any_of(origins.begin(), origins.end(), [&](const auto& origin) {
    return origin.first.rfind(law_prefix, 0) == 0 && byOverride(origin.second);
  });
  return overrides;
}

bool leavesOutLawTable(const LawChoice& control, LawOverrides overrides) {
  return !control.parameters.empty() && !control.userLaw() && overrides.control && !overrides.law;
}

std::optional<std::pair<std::string, std::string>> lawTableProblem(const LawChoice& control, LawOverrides overrides) {
  if (control.parameters.empty() || control.userLaw() || leavesOutLawTable(control, overrides)) return std::nullopt;
  return std::pair{"law." + control.parameters.begin()->first,
                   fmt::format("the control {} takes no [law] parameters (only a user law does)", control.name())};
}

void KeyFailure::operator()(std::string_view key, const std::string& problem,
                            std::initializer_list<std::string_view> related) const {
  const auto set_at = origins_.find(key);
  std::string where = set_at != origins_.end() ? set_at->second : source_.string();
  for (std::string_view other : related) {
    const auto other_at = origins_.find(other);
    if (!byOverride(where) && other_at != origins_.end() && byOverride(other_at->second)) {
      where = other_at->second;
    }
  }
  throw InputError(fmt::format("{}: {}: {}", where, key, problem));
}

std::optional<KeyProblem> accelerationProfileProblem(const control::ControlParameters& parameters) {
  const control::AccelerationProfile& profile = parameters.acceleration;
  if (profile.accelerations.size() != profile.band_speeds.size() + 1) {
    return KeyProblem{"robot.accelerations",
                      fmt::format("needs one more entry than robot.acceleration_band_speeds ({}), got {}",
                                  profile.band_speeds.size(), profile.accelerations.size()),
                      {}};
  }
  if (!profile.band_speeds.empty() && profile.band_speeds.back() >= parameters.speed_limit) {
    return KeyProblem{"robot.acceleration_band_speeds", "must all lie below robot.speed_limit", "robot.speed_limit"};
  }
  return std::nullopt;
}

namespace {


void requireReadable(const KeyFailure& fail, std::string_view key, const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(key, fmt::format("no such file {}", file.string()));
  std::ifstream in(file);
  if (!in) fail(key, fmt::format("cannot read the file {}", file.string()));
}

void validatePerturbation(const Experiment& e, int robots, const KeyFailure& fail) {
  if (e.perturbation.duration > 0.0 && e.perturbation.robot >= robots) {
    fail("perturbation.robot", fmt::format("there is no robot {} among {} (robots count from 0)", e.perturbation.robot, robots));
  }
  if (e.perturbation.duration >= e.run.stall_time) {
    fail("stall_time", fmt::format("must be longer than perturbation.duration = {} s, or the braking reads as a deadlock",
                                   e.perturbation.duration));
  }
  if (e.perturbation.duration > 0.0 && e.perturbation.start >= e.run.max_time) {
    fail("perturbation.start", fmt::format("{} s is not before max_time = {} s", e.perturbation.start, e.run.max_time));
  }
}

void validateCircuit(Experiment& e, const KeyFailure& fail) {
  const auto& c = e.circuit;
  for (std::size_t k = 0; k < c.edges.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (c.edges[j] == c.edges[k]) fail("circuit.edges", fmt::format("lists edge '{}' twice", c.edges[k]));
    }
  }
  resolveLoop(e, fail);
  checkPlacement(e, fail);
  validatePerturbation(e, e.robots, fail);
}

// Why the plant takes no SUMO model, for the experiment's control or a fleet's.
constexpr const char* kPlantNeedsJamlabLaws =
    "the plant's merges are jamlab's own (its net has no junction logic), so SUMO's models would drive through them, "
    "and its stations need a law that brakes to stop on them";

// SUMO's models drive by themselves; the perturbation takes a robot over through libsumo
// for its duration and hands it back. Speed noise belongs to jamlab's free-driving mode,
// which SUMO's models do not have.
void validateSumoModel(const Experiment& e, const KeyFailure& fail) {
  if (e.run.scenario == ScenarioKind::plant) fail("control", kPlantNeedsJamlabLaws);
  if (e.noise.sigma > 0.0) {
    fail("noise.sigma", "applies to jamlab's controls only (their free-driving mode 3); for SUMO's Krauss model use "
                        "sumo.sigma, or seed a jam in any model with [perturbation]");
  }
  if (e.robot.sensing_delay > 0.0) fail("robot.sensing_delay", "applies to jamlab's controls only");
  if (!std::isinf(e.robot.max_deceleration)) fail("robot.max_deceleration", "applies to jamlab's controls only");
  if (!std::isinf(e.control.sensing_range)) fail("robot.sensing_range", "applies to jamlab's controls only");
  const control::RobotBehaviourParameters& b = e.behaviour;
  const std::pair<std::string_view, bool> behaviours[] = {
      {"robot.restart_wait", b.restart_wait > 0.0},         {"robot.restart_probability", b.restart_probability > 0.0},
      {"noise.braking_probability", b.braking_probability > 0.0}, {"robot.release_delay", b.release_delay > 0.0},
      {"robot.protective_stop_dwell", b.protective_stop_dwell > 0.0}, {"robot.actuation_delay", b.actuation_delay > 0.0}};
  for (const auto& [key, on] : behaviours) {
    if (on) fail(key, "applies to jamlab's controls only");
  }
}

void validatePlant(const Experiment& e, const KeyFailure& fail) {
  if (e.circuit.placement == Placement::insert) {
    fail("circuit.placement", "insert is for the circuit; the plant's robots start queued at the initial station and "
                              "leave it one by one with their tasks");
  }
  // [[fleet]] groups: jamlab's laws with the experiment's robot.length and d_min.
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    const FleetSettings& f = e.fleets[k];
    if (f.sumoModelAtStart() != nullptr) {
      fail(fmt::format("fleet[{}].{}", k, f.human_until > 0.0 ? "human_model" : "control"), kPlantNeedsJamlabLaws);
    }
    if (f.robot.length != e.robot.length || f.parameters.min_safety_distance != e.control.min_safety_distance) {
      fail(fmt::format("fleet[{}].{}", k, f.robot.length != e.robot.length ? "robot.length" : "robot.min_safety_distance"),
           fmt::format("the plant's robots are of one size: its stations stop a robot of robot.length = {} m on them and "
                       "its initial station queues them robot.min_safety_distance = {} m apart, so a fleet keeps both",
                       e.robot.length, e.control.min_safety_distance));
    }
  }
  requireRobotsFit(e, fail, "plant.robots", e.robots, plant::kMainLoopLength);
  validatePerturbation(e, e.robots, fail);
  if (e.control.trigger == control::DamperTrigger::stopped_ahead) {
    fail("damper.trigger", "stopped_ahead is for the circuit only (the plant senses no path to the first stopped robot ahead)");
  }
  requireReadable(fail, "plant.net", e.plant.net);
  requireReadable(fail, "plant.stations_file", e.plant.stations);
}

}  // namespace

void validate(Experiment& e, const Origins& origins) {
  const KeyFailure fail(e.source, origins);
  if (const auto problem = accelerationProfileProblem(e.control)) {
    if (problem->related.empty()) fail(problem->key, problem->problem);
    fail(problem->key, problem->problem, {problem->related});
  }
  if (e.output.trajectory_until < e.output.trajectory_from) {
    fail("output.trajectory_until", "must not come before output.trajectory_from", {"output.trajectory_from"});
  }
  if (e.output.trajectory && e.output.trajectory_from > e.run.max_time) {
    fail("output.trajectory_from",
         fmt::format("{} s lies after max_time = {} s, so no row would be written", e.output.trajectory_from, e.run.max_time),
         {"max_time"});
  }
  const std::pair<std::string_view, double> durations_in_steps[] = {{"robot.sensing_delay", e.robot.sensing_delay},
                                                                     {"robot.restart_wait", e.behaviour.restart_wait},
                                                                     {"robot.release_delay", e.behaviour.release_delay},
                                                                     {"robot.protective_stop_dwell",
                                                                      e.behaviour.protective_stop_dwell},
                                                                     {"robot.actuation_delay", e.behaviour.actuation_delay}};
  for (const auto& [key, seconds] : durations_in_steps) {
    const double steps = seconds / e.run.step_length;
    if (std::abs(steps - std::round(steps)) > 1e-9) {
      fail(key, fmt::format("must be a whole number of steps of {} s, got {}", e.run.step_length, seconds),
           {"step_length"});
    }
  }
  // The dwell's reading and spread shape a dwell; without one they would be silently inert.
  if (e.behaviour.protective_stop_dwell == 0.0) {
    if (e.behaviour.protective_stop != control::ProtectiveStop::safety_modes) {
      fail("robot.protective_stop", "needs robot.protective_stop_dwell > 0 (there is no dwell to assign)");
    }
    if (e.behaviour.protective_stop_dwell_from != control::DwellFrom::halt) {
      fail("robot.protective_stop_dwell_from", "needs robot.protective_stop_dwell > 0 (there is no dwell to start)");
    }
    if (e.behaviour.protective_stop_dwell_spread > 0.0) {
      fail("robot.protective_stop_dwell_spread", "needs robot.protective_stop_dwell > 0 (there is no dwell to spread)");
    }
  }
  if (e.control.inter_robot_distance == control::InterRobotDistance::centre &&
      !(e.robot.length < e.control.min_safety_distance)) {
    fail("robot.inter_robot_distance",
         fmt::format("centre needs robot.length ({} m) below robot.min_safety_distance ({} m), or robots could touch "
                     "before mode 1 brakes",
                     e.robot.length, e.control.min_safety_distance),
         {"robot.length", "robot.min_safety_distance"});
  }
  if (!std::isinf(e.control.sensing_range)) {
    if (e.control.sensing_range < e.control.min_safety_distance) {
      fail("robot.sensing_range", fmt::format("{} m lies below robot.min_safety_distance ({} m): mode 1 could never see "
                                              "the robot it must brake for",
                                              e.control.sensing_range, e.control.min_safety_distance));
    }
    // Only the built-in laws read it; a user law gets the observations as sensed.
    const bool any_user_law = e.fleets.empty() ? e.run.control.userLaw()
                                               : std::any_of(e.fleets.begin(), e.fleets.end(),
                                                             [](const FleetSettings& f) { return f.control.userLaw(); });
    if (any_user_law) fail("robot.sensing_range", "applies to jamlab's built-in laws (previous, acc1, acc2) only");
  }
  if (const auto refused = lawTableProblem(e.run.control, lawOverrides(origins, ""))) fail(refused->first, refused->second);
  assignFleetMembers(e, fail);
  // SUMO's models alone: the settings of jamlab's laws would do nothing.
  const bool law_driven = e.fleets.empty() ? !e.run.control.drivenBySumo()
                                           : std::any_of(e.fleets.begin(), e.fleets.end(),
                                                         [](const FleetSettings& f) { return f.lawDriven(); });
  if (!law_driven) validateSumoModel(e, fail);
  if (e.run.scenario == ScenarioKind::plant) {
    validatePlant(e, fail);
  } else {
    validateCircuit(e, fail);
    placeRobots(e, fail);  // where SUMO inserts them, last: every other rule holds by then
  }
}

}  // namespace jamlab::config
