#pragma once
// Whether the user laws in shared libraries an experiment names can be made, before any run
// starts (a sweep checks every run so; the run itself makes them again).

#include "config/experiment.hpp"

namespace jamlab::laws {

// Makes every plugin law the experiment names (its control, or each fleet's) and drops it:
// loadable, its ABI, the [law] table against its parameters, create. Throws the InputError
// makeLaw (makeFleetLaw) throws.
void checkPluginLaws(const config::Experiment& experiment);

}  // namespace jamlab::laws
