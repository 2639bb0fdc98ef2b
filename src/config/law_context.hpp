#pragma once
// What a law reads of its run when it is made (laws::makeLaw), resolved from the experiment
// for the whole run or for one [[fleet]] group: its vehicles' car parameters and length, the
// step, the seed and the experiment file errors name. Laws get nothing else of the experiment.

#include <cstdint>
#include <filesystem>

#include "control/control_law.hpp"

namespace jamlab::config {

struct LawContext {
  control::ControlParameters parameters;  // robot.* and damper.*
  double robot_length = 0.0;              // m, robot.length: the centre reading adds it
  double step_length = 1.0;               // s, the control's sampling time Δt (III-C)
  std::uint64_t seed = 1;                 // run.seed
  std::filesystem::path source;           // the experiment file, first in a law's errors
};

}  // namespace jamlab::config
