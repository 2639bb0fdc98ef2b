#include "laws/law_check.hpp"

#include "config/law_contexts.hpp"
#include "laws/make_law.hpp"

namespace jamlab::laws {

void checkPluginLaws(const config::Experiment& experiment) {
  if (experiment.law.kind == config::LawChoice::Kind::plugin) {
    makeLaw(experiment.law, config::lawContext(experiment));
  }
  for (std::size_t k = 0; k < experiment.fleets.size(); ++k) {
    const config::FleetSettings& fleet = experiment.fleets[k];
    if (experiment.fleet_laws[k].kind == config::LawChoice::Kind::plugin) {
      makeFleetLaw(experiment.fleet_laws[k], config::lawContext(experiment, fleet), fleet.name);
    }
  }
}

}  // namespace jamlab::laws
