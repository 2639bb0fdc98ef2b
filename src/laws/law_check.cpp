#include "laws/law_check.hpp"

#include "config/law_contexts.hpp"
#include "laws/make_law.hpp"

namespace jamlab::laws {

void checkPluginLaws(const config::Experiment& experiment) {
  if (experiment.run.control.kind == config::LawChoice::Kind::plugin) {
    makeLaw(experiment.run.control, config::lawContext(experiment));
  }
  for (const config::FleetSettings& fleet : experiment.fleets) {
    if (fleet.control.kind == config::LawChoice::Kind::plugin) {
      makeFleetLaw(fleet.control, config::lawContext(experiment, fleet), fleet.name);
    }
  }
}

}  // namespace jamlab::laws
