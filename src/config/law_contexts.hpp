#pragma once
// What the run's law, or a [[fleet]] group's, reads of a loaded experiment (laws::makeLaw).

#include "config/experiment.hpp"
#include "config/law_context.hpp"

namespace jamlab::config {

// The run's law: the experiment's car parameters, step, seed and file.
LawContext lawContext(const Experiment& experiment);
// A fleet's law: its own car parameters, the run's step, seed and file.
LawContext lawContext(const Experiment& experiment, const FleetSettings& fleet);

}  // namespace jamlab::config
