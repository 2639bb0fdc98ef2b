#pragma once
// What one step of a run hands from part to part (sim/run.hpp): the clock, the law's view of
// every vehicle, the decisions taken from it, and the run's counts of SUMO's safety events.

#include "control/control_law.hpp"

namespace jamlab::sim {

struct StepContext {
  double step_length = 1.0;  // Δt [s], SUMO's step and the laws' sampling time
  long long steps = 0;       // steps SUMO has taken since the vehicles were inserted
  // One entry per vehicle the run may hold, indexed as the trajectory's `robot`; a vehicle
  // not present (not inserted yet, or gone) has the neutral entries of Observations::resize.
  control::Observations observations;
  control::Decisions decisions;
  long long collisions = 0;  // as SUMO reports them, summed over steps
  long long teleports = 0;

  double time() const { return static_cast<double>(steps) * step_length; }  // s
};

}  // namespace jamlab::sim
