#pragma once
// The SUMO files of a circuit run, written into its run directory so that the same
// scenario opens in sumo-gui: a copy of the network, the robots' routes and a .sumocfg.

#include <filesystem>
#include <string>
#include <vector>

#include "config/experiment.hpp"

namespace jamlab::circuit {

// SUMO's id of a robot among `robots`: "r" and the index, zero-padded to one width so that
// index order is the ids' string order, the order of SUMO's vehicle dictionary; reading
// robots in index order then walks that tree along neighbouring paths (cache-friendly).
std::string vehicleId(std::size_t robot, std::size_t robots);

// Writes circuit.net.xml, circuit.rou.xml and circuit.sumocfg into `directory` and returns
// the path of the .sumocfg. Each robot departs on the edge its place lies on (`positions`,
// config::initialPositions: on an edge, as the loader checked).
std::filesystem::path writeScenarioFiles(const config::Experiment& experiment, const std::vector<double>& positions,
                                         const std::filesystem::path& directory);

}  // namespace jamlab::circuit
