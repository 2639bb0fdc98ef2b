#pragma once
// What the loader must know of SUMO to refuse a bad experiment before any output exists:
// the names of SUMO's standard outputs, the vType attributes jamlab writes itself
// (scenario/sumo_files.cpp), and what SUMO 1.15 cannot do with a model. SUMO itself is
// not linked here.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jamlab::config {

// SUMO's option for an output of output.sumo ("summary" -> "summary-output"), or nullptr for
// a name that is none; sumoOutputNames() lists the names.
const char* sumoOutputOption(std::string_view name);
std::vector<std::string_view> sumoOutputNames();

// Why a vType attribute cannot be a sumo.parameters.* key, when jamlab writes it itself from
// the robot's parameters (SUMO refuses a vType that names one twice); nullopt when free.
std::optional<std::string_view> vTypeAttributeSetByJamlab(std::string_view attribute);

// Why SUMO's `model` cannot drive a group until human_until and then hand it to a law, or
// nullopt when it can.
std::optional<std::string> handOverProblem(std::string_view model);

}  // namespace jamlab::config
