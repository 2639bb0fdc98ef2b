#pragma once
// SUMO input files shared by the scenarios: the robots' vehicle type and the .sumocfg that
// ties a run directory's files together so the same scenario opens in sumo-gui.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config/experiment.hpp"

namespace jamlab::scenario {

// The <vType id="robot"> element. SUMO's own model (Krauss) drives these robots only when
// nobody overrides their speed, as in a plain `sumo -c`; minGap = d_min keeps the same
// safety margin there.
std::string robotVType(const config::Experiment& experiment);
// A vType `id` from the experiment's vehicle parameters, with `driver`'s carFollowModel,
// sumo.sigma and sumo.parameters when it names a SUMO model (a [[fleet]] group's type).
std::string robotVType(const config::Experiment& experiment, std::string_view id, const config::LawChoice& driver);
// The vTypes of the run's vehicles: robotVType's "robot", or with [[fleet]] groups one per
// group, named after it, with the SUMO model that drives it at the start. type_of[i] is
// vehicle i's type (experiment.robots entries).
std::string robotVTypes(const config::Experiment& experiment, std::vector<std::string_view>& type_of);

struct SumoConfiguration {
  std::string net;         // file names inside the run directory
  std::string routes;
  std::string additional;  // empty: none
  std::string stop_output; // empty: none
  // false: SUMO runs without junction-internal lanes (--no-internal-links), so a vehicle
  // goes from an edge's end straight onto the next edge and SUMO skips its junction-blocking
  // check (MSVehicle::checkRewindLinkLanes), which only runs with internal lanes.
  bool internal_links = true;
};

// Writes `path`, sumo-gui's view settings for a live view: robots coloured by speed (red
// standing, yellow at half the speed limit, green at it), drawn at least 2 m long so the
// paper's 0.5 m robots show on a 120 m loop.
void writeGuiSettings(const std::filesystem::path& path, const config::Experiment& experiment);

// Writes `path` (a .sumocfg) with the processing options every jamlab run uses.
void writeSumoConfiguration(const std::filesystem::path& path, const config::Experiment& experiment,
                            const SumoConfiguration& files);

}  // namespace jamlab::scenario
