#pragma once
// The one place that maps an experiment's `scenario` to the class that runs it.

#include <memory>

#include "config/experiment.hpp"
#include "sim/scenario.hpp"

namespace jamlab::sim {

std::unique_ptr<Scenario> makeScenario(const config::Experiment& experiment);

}  // namespace jamlab::sim
