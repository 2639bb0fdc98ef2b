#pragma once
// Where the circuit's robots stand at the start, from circuit.placement (checked when the
// experiment loaded, so this never fails for a loaded experiment).

#include <vector>

#include "config/experiment.hpp"

namespace jamlab::config {

// Front-bumper loop position of each robot at the start [m], from circuit.placement.
// Robot k+1 is ahead of robot k for the even placement; robot 0 heads a queue. SUMO inserts
// vehicles on edges only, so on a loop with junction lanes the even and queue placements
// count along its edges alone (a junction lane between two robots widens their gap), and
// the loader refuses a listed position on a junction lane and robots that then come within
// d_min of each other. The insert placement gives robot 0's place alone.
std::vector<double> initialPositions(const Experiment& experiment);

}  // namespace jamlab::config
