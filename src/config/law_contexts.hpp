#pragma once
// What the run's law, or a [[fleet]] group's, reads of an experiment (laws::makeLaw), and
// what else reads the distance between robots as the laws measure it (the robots'
// behaviour, the insert placement): the car parameters with the robots' length, robot.length.

#include "config/law_context.hpp"
#include "config/spec.hpp"

namespace jamlab::config {

// The run's law: the experiment's car parameters, step, seed and file.
LawContext lawContext(const ExperimentSpec& experiment);
// A fleet's law: its own car parameters, the run's step, seed and file.
LawContext lawContext(const ExperimentSpec& experiment, const FleetSettings& fleet);

}  // namespace jamlab::config
