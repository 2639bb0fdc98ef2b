#include "sim/scenarios.hpp"

#include "sim/circuit_scenario.hpp"
#include "sim/plant_scenario.hpp"

namespace jamlab::sim {

std::unique_ptr<Scenario> makeScenario(const config::Experiment& experiment) {
  switch (experiment.run.scenario) {
    case config::ScenarioKind::plant: return std::make_unique<PlantScenario>(experiment);
    case config::ScenarioKind::circuit: break;
  }
  return std::make_unique<CircuitScenario>(experiment);
}

}  // namespace jamlab::sim
