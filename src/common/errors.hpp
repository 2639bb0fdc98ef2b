#pragma once
// The two ways a run can fail, each with its exit status: bad input (the experiment, an
// override, a missing file) is the user's to fix; a simulation error is SUMO refusing or
// failing mid-run.

#include <stdexcept>
#include <string>

namespace jamlab {

inline constexpr int kExitInputError = 2;
inline constexpr int kExitSimulationError = 1;

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace jamlab
