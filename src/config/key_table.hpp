#pragma once
// The one table of an experiment's keys: each key's reader (type and checks on its value)
// and writer (its resolved value in summary.json). Internal to the loader.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "config/experiment.hpp"
#include "config/toml_value.hpp"

namespace jamlab::config {

inline constexpr std::string_view kSumoParameterPrefix = "sumo.parameters.";
inline constexpr std::string_view kLawParameterPrefix = "law.";
inline constexpr std::string_view kFleetPrefix = "fleet.";
// How `--set` names the keys of the fleet `fleet`: "fleet.<name>.".
inline std::string fleetKeyPrefix(std::string_view fleet) { return std::string(kFleetPrefix) + std::string(fleet) + "."; }

struct Binding {
  std::string_view key;
  std::function<void(const Value&, ExperimentSpec&)> read;  // into what the user wrote
  std::function<nlohmann::ordered_json(const Experiment&)> write;  // as resolved, for summary.json
};

const std::vector<Binding>& bindings();

// The binding of `key`; an unknown key is an InputError naming `origin`, with the nearest
// known key when one is close ("did you mean").
const Binding& findBinding(std::string_view key, const Origin& origin);

// Reads one key into `e`: a bound parameter, a free vType attribute of a SUMO model
// (sumo.parameters.*) or a user law's parameter (law.*).
void applyKey(const std::string& key, const Value& value, const Origin& origin, ExperimentSpec& e);

// The experiment keys a fleet may set for itself: its vehicle type and its law's car
// parameters (damper.trigger decides what the whole run senses, so it is the experiment's).
bool fleetMaySet(std::string_view key);

// A number as the resolved configuration writes it (inf as "inf").
nlohmann::ordered_json toJson(double x);

// What a user law was made from, into the resolved configuration `json` (summary.json).
void recordUserLaw(const ResolvedLaw& law, nlohmann::ordered_json& json);

std::string_view placementName(Placement p);
std::string_view insertRoomBehindName(InsertRoomBehind r);

}  // namespace jamlab::config
