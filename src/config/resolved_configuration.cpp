// What the loaded experiment says about itself: the resolved configuration summary.json
// records (keyed as in the experiment file), and the settings that would have no effect.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "config/experiment.hpp"
#include "config/key_table.hpp"

namespace jamlab::config {

std::string_view scenarioName(ScenarioKind kind) { return kind == ScenarioKind::plant ? "plant" : "circuit"; }

std::string controlName(const RunSettings& run) {
  return run.control.name();
}

namespace {

// "law.v_des, law.max_accel left out: control acc1, named by an override, takes no [law] parameters ..."
std::string leftOutWarning(const ResolvedLaw& control) {
  std::vector<std::string> keys;
  for (const std::string& name : control.left_out) keys.push_back(std::string(kLawParameterPrefix) + name);
  return fmt::format("{} left out: control {}, named by an override, takes no [law] parameters (the file's are for "
                     "its own control)",
                     fmt::join(keys, ", "), control.name());
}

}  // namespace

std::vector<std::string> ineffectiveSettings(const Experiment& e) {
  std::vector<std::string> warnings;
  if (e.fleets.empty() && !e.law.left_out.empty()) warnings.push_back(leftOutWarning(e.law));
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    if (!e.fleet_laws[k].left_out.empty()) {
      warnings.push_back(fmt::format("fleet {}: {}", e.fleets[k].name, leftOutWarning(e.fleet_laws[k])));
    }
  }
  // A top-level sumo.sigma is every fleet's default: it does nothing only if no fleet that
  // takes it is driven by Krauss. A fleet's own sumo.sigma is its alone.
  bool top_level_sigma_used = false;
  for (const FleetSettings& f : e.fleets) {
    const LawChoice* model = f.sumoModelAtStart();
    const bool krauss = model && model->sumo_model == "Krauss";
    if (f.sumo_sigma == e.run.sumo_sigma) {
      top_level_sigma_used = top_level_sigma_used || krauss;
    } else if (f.sumo_sigma > 0.0 && !krauss) {
      warnings.push_back(fmt::format("fleet {}: sumo.sigma = {} does nothing: {} (only SUMO's Krauss uses sigma)", f.name,
                                     f.sumo_sigma, model ? "its SUMO model is " + model->sumo_model : "a jamlab law drives it"));
    }
  }
  if (!e.fleets.empty()) {
    // readFleets gives no fleet the top-level [law] table, not even one that takes the
    // top-level user law.
    std::vector<std::string> top_level_law;
    for (const auto& [name, value] : e.run.control.parameters) top_level_law.push_back(std::string(kLawParameterPrefix) + name);
    if (!top_level_law.empty()) {
      warnings.push_back(fmt::format("{} {} nothing: with [[fleet]] groups a [law] table is each fleet's own "
                                     "(fleet.<name>.law.*)",
                                     fmt::join(top_level_law, ", "), top_level_law.size() == 1 ? "does" : "do"));
    }
    if (e.run.sumo_sigma > 0.0 && !top_level_sigma_used) {
      warnings.push_back(fmt::format("sumo.sigma = {} does nothing: no fleet that takes it is driven by SUMO's Krauss "
                                     "(only Krauss uses sigma)",
                                     e.run.sumo_sigma));
    }
    return warnings;
  }
  // Of the models jamlab offers, only Krauss has SUMO's driver imperfection.
  if (e.run.sumo_sigma > 0.0 && e.run.control.sumo_model != "Krauss") {
    warnings.push_back(!e.run.control.drivenBySumo()
                           ? fmt::format("sumo.sigma = {} does nothing: jamlab's law {} drives, not SUMO's model "
                                         "(noise.sigma is the laws' speed noise)",
                                         e.run.sumo_sigma, controlName(e.run))
                           : fmt::format("sumo.sigma = {} does nothing: SUMO's {} model has no driver imperfection "
                                         "(only Krauss uses sigma); the run is noise-free",
                                         e.run.sumo_sigma, e.run.control.sumo_model));
  }
  return warnings;
}

nlohmann::ordered_json resolvedConfiguration(const Experiment& experiment) {
  nlohmann::ordered_json json;
  for (const Binding& b : bindings()) {
    nlohmann::ordered_json* target = &json;
    std::string_view rest = b.key;
    for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      target = &(*target)[std::string(rest.substr(0, dot))];
      rest.remove_prefix(dot + 1);
    }
    (*target)[std::string(rest)] = b.write(experiment);
  }
  json["sumo"]["parameters"] = experiment.run.sumo_parameters;
  if (!experiment.fleets.empty()) {
    // What drove each group is its fleet's control; the top-level one drives nothing.
    json.erase("control");
  } else {
    for (const auto& [name, value] : experiment.law.parameters) json["law"][name] = toJson(value);  // inf as "inf"
    recordUserLaw(experiment.law, json);
  }
  for (std::size_t k = 0; k < experiment.fleets.size(); ++k) {
    const FleetSettings& f = experiment.fleets[k];
    nlohmann::ordered_json fleet;
    fleet["name"] = f.name;
    fleet["count"] = f.count;
    fleet["control"] = f.control.name();
    if (f.human_until > 0.0) {
      fleet["human_until"] = f.human_until;
      fleet["human_model"] = f.human_model.name();
    }
    fleet["indices"] = experiment.fleet_members[k];
    // Its vehicle and law settings as the experiment's keys write them.
    const Experiment settings = fleetExperiment(experiment, f);
    const nlohmann::ordered_json all = resolvedConfiguration([&] {
      Experiment bare = settings;
      bare.fleets.clear();
      bare.fleet_members.clear();
      return bare;
    }());
    for (const Binding& b : bindings()) {
      if (b.key == "sumo.sigma" || (fleetMaySet(b.key) && b.key.rfind("sumo.", 0) != 0)) {
        const auto dot = b.key.find('.');
        fleet[std::string(b.key.substr(0, dot))][std::string(b.key.substr(dot + 1))] =
            all[std::string(b.key.substr(0, dot))][std::string(b.key.substr(dot + 1))];
      }
    }
    fleet["sumo"]["parameters"] = f.sumo_parameters;
    for (const auto& [name, value] : experiment.fleet_laws[k].parameters) fleet["law"][name] = toJson(value);
    recordUserLaw(experiment.fleet_laws[k], fleet);
    json["fleet"].push_back(std::move(fleet));
  }
  return json;
}

}  // namespace jamlab::config
