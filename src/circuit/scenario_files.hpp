#pragma once
// The SUMO files of a circuit run, written into its run directory so that the same
// scenario opens in sumo-gui: a copy of the network, the robots' routes and a .sumocfg.

#include <filesystem>
#include <string>
#include <vector>

#include "config/experiment.hpp"

namespace jamlab::circuit {

// Front-bumper loop position of each robot at the start [m], from circuit.placement.
// Robot k+1 is ahead of robot k for the even placement; robot 0 heads a queue. SUMO inserts
// vehicles on edges only, so on a loop with junction lanes the even and queue placements
// count along its edges alone (a junction lane between two robots widens their gap), a
// listed position on a junction lane is an InputError, and so are robots that then come
// within d_min of each other. The insert placement gives robot 0's place alone.
std::vector<double> initialPositions(const config::Experiment& experiment);

// SUMO's id of a robot among `robots`: "r" and the index, zero-padded to one width so that
// index order is the ids' string order, the order of SUMO's vehicle dictionary; reading
// robots in index order then walks that tree along neighbouring paths (cache-friendly).
std::string vehicleId(std::size_t robot, std::size_t robots);

// Writes circuit.net.xml, circuit.rou.xml and circuit.sumocfg into `directory` and returns
// the path of the .sumocfg. Each robot departs on the edge its place lies on.
std::filesystem::path writeScenarioFiles(const config::Experiment& experiment, const std::vector<double>& positions,
                                         const std::filesystem::path& directory);

}  // namespace jamlab::circuit
