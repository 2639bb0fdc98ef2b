#include "laws/make_law.hpp"

#include <fmt/format.h>

#include "common/errors.hpp"
#include "laws/plugin_law.hpp"
#include "laws/python_law.hpp"

namespace jamlab::laws {

std::unique_ptr<control::SpeedLaw> makeLaw(const config::ResolvedLaw& choice, const config::LawContext& context) {
  switch (choice.kind) {
    case config::LawChoice::Kind::builtin:
      return std::make_unique<control::BuiltinLaw>(control::ControlLaw(choice.law, context.parameters, context.robot_length, context.step_length));
    case config::LawChoice::Kind::sumo: return nullptr;
    case config::LawChoice::Kind::plugin: return std::make_unique<PluginLaw>(choice, context);
    case config::LawChoice::Kind::python:
      return std::make_unique<PythonLaw>(
          choice, PythonLawRun{context.parameters.speed_limit, context.step_length, context.seed, context.source});
  }
  return nullptr;
}

std::unique_ptr<control::SpeedLaw> makeFleetLaw(const config::ResolvedLaw& choice, const config::LawContext& context,
                                                std::string_view fleet) {
  try {
    return makeLaw(choice, context);
  } catch (const InputError& error) {
    throw InputError(fmt::format("fleet {}: {}", fleet, error.what()));  // a user law refusing the fleet's [law]
  }
}

}  // namespace jamlab::laws
