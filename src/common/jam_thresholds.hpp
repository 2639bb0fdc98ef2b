#pragma once
// What counts as a jam, a stop and a braking (analysis/jam_metrics.hpp): an experiment's
// [jam] table. The defaults suit the paper's robots (jams of standing robots at about 1 m
// spacing); road vehicles, which queue at several metres and crawl rather than stand, set
// their own (experiments/sugiyama-ring.toml). Here, below both, so that the experiment
// loader can read the table without knowing the metrics.

namespace jamlab {

struct JamThresholds {
  double slow_speed = 0.1;       // m/s; slower robots may belong to a jam
  double cluster_gap = 5.0;      // m between the fronts of neighbouring slow robots in one jam
  int min_size = 2;              // robots
  double min_duration = 20.0;    // s a jam must last to count
  double stop_speed = 1e-3;      // m/s, for stop events
  double braking = 0.1;          // m/s², deceleration that starts a braking event
};

}  // namespace jamlab
