// The [[fleet]] groups of mixed traffic (docs/experiments.md, "Mixed traffic"): each read
// over a copy of the experiment's settings and checked; resolved, given its vehicles.

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "common/errors.hpp"
#include "config/key_table.hpp"
#include "config/loading.hpp"
#include "config/sumo_vocabulary.hpp"

namespace jamlab::config {
namespace {

// One key of a fleet, `value` naming it as fleet[k].<key> in errors.
void applyFleetKey(const std::string& key, const Value& value, const Origin& origin, FleetSettings& fleet,
                   ExperimentSpec& settings) {
  if (key == "name") {
    fleet.name = value.text();
    const bool name_ok = !fleet.name.empty() && std::all_of(fleet.name.begin(), fleet.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!name_ok) value.fail(fmt::format("'{}' is not a group name (letters, digits, '_' and '-')", fleet.name));
  } else if (key == "count") {
    fleet.count = requireInt(value, value.integer(), 1);
  } else if (key == "control") {
    findBinding(key, origin).read(value, settings);  // as the experiment's control (a plugin's library resolved)
  } else if (key == "human_until") {
    fleet.human_until = positiveReal(value);
  } else if (key == "human_model") {
    if (const auto problem = parseLawChoice(value.text(), fleet.human_model)) value.fail(*problem);
    if (!fleet.human_model.drivenBySumo()) value.fail("must name a SUMO model (sumo:<model>), the driver before human_until");
  } else if (key == "indices") {
    fleet.indices = value.integers();
  } else if (fleetMaySet(key)) {
    applyKey(key, value, origin, settings);
  } else {
    value.fail("is not a fleet setting (name, count, control, human_until, human_model, indices, robot.length, "
               "robot.speed_limit, robot.accelerations, robot.acceleration_band_speeds, robot.braking_rate, "
               "robot.min_safety_distance, robot.response_time, robot.max_deceleration, damper.* but damper.trigger, "
               "sumo.sigma, "
               "sumo.parameters.*, law.*)");
  }
}

// Every leaf of a table as (dotted key, node).
void leaves(const toml::table& table, const std::string& prefix,
            std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      leaves(*sub, key, out);
    } else {
      out.emplace_back(key, &node);
    }
  }
}

}  // namespace

void readFleets(const FleetInput& input, const Origins& origins, ExperimentSpec& e) {
  for (std::size_t k = 0; k < input.tables.size(); ++k) {
    const toml::table& table = input.tables[k].first;
    const Origin& origin = input.tables[k].second;  // not a structured binding: the lambdas below capture it
    FleetSettings fleet;
    ExperimentSpec settings = e;
    settings.run.control.parameters.clear();  // a fleet's [law] table is its own
    std::vector<std::pair<std::string, const toml::node*>> keys;
    leaves(table, "", keys);
    for (const auto& [key, node] : keys) {
      const std::string named = fmt::format("fleet[{}].{}", k, key);
      applyFleetKey(key, Value(*node, origin, named), origin, fleet, settings);
    }
    if (fleet.name.empty()) throw InputError(fmt::format("{}: fleet[{}].name: is missing", origin.where, k));
    for (const FleetInput::Override& o : input.overrides) {
      if (o.fleet != fleet.name) continue;
      const std::string named = fleetKeyPrefix(o.fleet) + o.key;
      applyFleetKey(o.key, Value(*o.value.get("v"), o.origin, named), o.origin, fleet, settings);
    }
    if (fleet.count == 0) throw InputError(fmt::format("{}: fleet[{}].count: is missing", origin.where, k));
    for (std::size_t j = 0; j < e.fleets.size(); ++j) {
      if (e.fleets[j].name == fleet.name) {
        throw InputError(fmt::format("{}: fleet[{}].name: '{}' names fleet[{}] already", origin.where, k, fleet.name, j));
      }
    }
    const auto fail = [&](std::string_view key, const std::string& problem) {
      throw InputError(fmt::format("{}: fleet[{}].{}: {}", origin.where, k, key, problem));
    };
    fleet.control = settings.run.control;
    if ((fleet.human_until > 0.0) != fleet.human_model.drivenBySumo()) {
      fail(fleet.human_until > 0.0 ? "human_model" : "human_until",
           "human_until and human_model go together (SUMO's human_model drives the group until human_until)");
    }
    if (fleet.human_until > 0.0) {
      if (const auto problem = handOverProblem(fleet.human_model.sumo_model)) fail("human_model", *problem);
    }
    if (fleet.human_until > 0.0 && fleet.control.drivenBySumo()) {
      fail("human_until", fmt::format("switches to a jamlab law, but control = \"{}\" is SUMO's", fleet.control.name()));
    }
    // The experiment's value is every fleet's default; a fleet's own bounds its law alone.
    if (fleet.control.drivenBySumo() && settings.robot.max_deceleration != e.robot.max_deceleration) {
      fail("robot.max_deceleration",
           fmt::format("bounds a jamlab law's command, but control = \"{}\" is SUMO's", fleet.control.name()));
    }
    if (const auto refused = lawTableProblem(fleet.control, lawOverrides(origins, fleetKeyPrefix(fleet.name)))) {
      fail(refused->first, refused->second);
    }
    if (const auto problem = accelerationProfileProblem(settings.control)) fail(problem->key, problem->problem);
    if (!fleet.indices.empty() && static_cast<int>(fleet.indices.size()) != fleet.count) {
      fail("indices", fmt::format("lists {} vehicles for count = {}", fleet.indices.size(), fleet.count));
    }
    fleet.robot = settings.robot;
    fleet.parameters = settings.control;
    fleet.sumo_sigma = settings.run.sumo_sigma;
    fleet.sumo_parameters = settings.run.sumo_parameters;
    e.fleets.push_back(std::move(fleet));
  }
  for (const FleetInput::Override& o : input.overrides) {
    const bool known = std::any_of(e.fleets.begin(), e.fleets.end(), [&](const FleetSettings& f) { return f.name == o.fleet; });
    if (!known) throw InputError(fmt::format("{}: fleet.{}.{}: there is no fleet named '{}'", o.origin.where, o.fleet, o.key, o.fleet));
  }
}

Experiment fleetExperiment(const Experiment& experiment, const FleetSettings& fleet) {
  Experiment settings = experiment;
  settings.run.control = fleet.control;
  settings.run.sumo_sigma = fleet.sumo_sigma;
  settings.run.sumo_parameters = fleet.sumo_parameters;
  settings.robot = fleet.robot;
  settings.control = fleet.parameters;
  return settings;
}

const LawChoice* FleetSettings::sumoModelAtStart() const {
  if (human_until > 0.0) return &human_model;
  return control.drivenBySumo() ? &control : nullptr;
}

void assignFleetMembers(Experiment& e, const KeyFailure& fail) {
  if (e.fleets.empty()) return;
  const bool plant = e.run.scenario == ScenarioKind::plant;
  int total = 0;
  for (const FleetSettings& f : e.fleets) total += f.count;
  const std::string_view robots_key = plant ? "plant.robots" : "circuit.robots";
  const int robots_written = plant ? e.plant.robots : e.circuit.robots;
  if (fail.wasSet(robots_key) && robots_written != total) {
    fail(robots_key, fmt::format("is {}, but the fleets' counts sum to {} (leave {} out with [[fleet]])", robots_written,
                                 total, robots_key));
  }
  e.robots = total;
  if (!plant && e.circuit.placement == Placement::queue) {
    fail("circuit.placement", "queue does not take [[fleet]] groups; place them even or as a list");
  }
  std::vector<int> owner(static_cast<std::size_t>(total), -1);
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    for (int index : e.fleets[k].indices) {
      if (index < 0 || index >= total) {
        fail(fmt::format("fleet[{}].indices", k),
             fmt::format("vehicle {} is not among the fleets' {} vehicles (they count from 0)", index, total));
      }
      int& taken = owner[static_cast<std::size_t>(index)];
      if (taken >= 0) fail(fmt::format("fleet[{}].indices", k), fmt::format("vehicle {} is in fleet[{}] already", index, taken));
      taken = static_cast<int>(k);
    }
  }
  std::size_t next = 0;
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    if (!e.fleets[k].indices.empty()) continue;
    for (int n = 0; n < e.fleets[k].count; ++n) {
      while (owner[next] >= 0) ++next;
      owner[next] = static_cast<int>(k);
    }
  }
  e.fleet_members.assign(e.fleets.size(), {});
  for (std::size_t i = 0; i < owner.size(); ++i) {
    e.fleet_members[static_cast<std::size_t>(owner[i])].push_back(static_cast<int>(i));
  }
}


}  // namespace jamlab::config
