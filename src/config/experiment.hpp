#pragma once
// An experiment as it runs: what the user wrote (ExperimentSpec, spec.hpp) and what the
// loader derived from it, each derived value here and never written back into the spec: the
// circuit's loop read from its net, the number of vehicles, the vehicles of each [[fleet]],
// the laws as the run takes them.
// Unknown keys, wrong types and bad values are InputErrors naming the file and the key, all
// raised while loading, before any output exists.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config/spec.hpp"
#include "network/loop_network.hpp"

namespace jamlab::config {

struct Experiment : ExperimentSpec {
  // The circuit's loop as read from its net: its edges in driving order, the segments
  // (junction lanes included) with their lengths, and its perimeter [m], which
  // circuit.perimeter, if given, matched. Empty on the plant.
  network::Loop loop;
  // Vehicles in the run: plant.robots on the plant, circuit.robots on the circuit, or with
  // [[fleet]] groups the sum of their counts.
  int robots = 0;
  // fleet_members[k]: the vehicle indices fleets[k] holds, increasing (indices, else the next
  // free ones in declaration order).
  std::vector<std::vector<int>> fleet_members;
  // What drives the robots (run.control with the [law] table that applies, a user law's
  // digest); with fleets, fleet_laws[k] drives fleets[k] and `law` nothing.
  ResolvedLaw law;
  std::vector<ResolvedLaw> fleet_laws;
};

// The insert placement's gap [m, an inter-robot distance]: circuit.insert_gap, or d_min.
inline double insertGap(const Experiment& e) { return e.circuit.insert_gap.value_or(e.control.min_safety_distance); }

// The experiment as one fleet sees it: its control, [law], vehicle and law parameters in
// place of the experiment's, for the fleet's vType and its keys in the resolved configuration.
Experiment fleetExperiment(const Experiment& experiment, const FleetSettings& fleet);

// Reads `file` and applies `overrides` ("key=value", value in TOML syntax, bare words taken
// as strings), then validates and resolves the whole; throws InputError naming the file, key
// and problem. A relative path in an override resolves against `override_base` (a sweep's
// directory for its [set] and [[vary]] values), the current directory when empty.
Experiment loadExperiment(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                          const std::filesystem::path& override_base = {});

// The same for an experiment already in memory: `source` names it in errors and its
// directory resolves relative paths, as the file's would. InputError is the only exception
// it throws for any text (the fuzz target holds it to that).
Experiment loadExperimentText(std::string_view text, const std::filesystem::path& source,
                              const std::vector<std::string>& overrides = {},
                              const std::filesystem::path& override_base = {});

// What the experiment sets that will have no effect on the run, one sentence each: jamlab
// prints them on stderr and keeps them in summary.json (results.warnings). Empty if none.
std::vector<std::string> ineffectiveSettings(const Experiment& experiment);

// Every parameter as resolved, keyed as in the experiment file.
nlohmann::ordered_json resolvedConfiguration(const Experiment& experiment);

}  // namespace jamlab::config
