#pragma once
// What the jam metrics (jam_metrics.hpp) read of a run: the thresholds of its [jam] table
// and the length of the loop the trajectory's positions lie on.

#include "common/jam_thresholds.hpp"

namespace jamlab::analysis {

struct JamParameters : JamThresholds {
  double perimeter = 120.0;  // m, of the loop (a run's: the loop read from its net)
};

}  // namespace jamlab::analysis
