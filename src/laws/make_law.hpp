#pragma once
// The one place that turns a control choice into the law object that drives its vehicles;
// the runs hold only the control::SpeedLaw interface. A law gets the narrow context it reads
// (config::LawContext), never the experiment.

#include <memory>
#include <string_view>

#include "config/law_choice.hpp"
#include "config/law_context.hpp"
#include "control/speed_law.hpp"

namespace jamlab::laws {

// The law `choice` names, with the context's car parameters and step. A choice SUMO drives
// has no law: nullptr. Throws InputError naming the control when the law cannot be made.
std::unique_ptr<control::SpeedLaw> makeLaw(const config::ResolvedLaw& choice, const config::LawContext& context);

// The law of the [[fleet]] group `fleet`: makeLaw, its InputError prefixed "fleet <name>: ".
std::unique_ptr<control::SpeedLaw> makeFleetLaw(const config::ResolvedLaw& choice, const config::LawContext& context,
                                                std::string_view fleet);

}  // namespace jamlab::laws
