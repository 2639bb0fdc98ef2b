#pragma once
// What counts as a jam, a stop and a braking (jam_metrics.hpp). The defaults suit the
// paper's robots (jams of standing robots at about 1 m spacing); road vehicles, which queue
// at several metres and crawl rather than stand, set their own in an experiment's [jam]
// table (experiments/sugiyama-ring.toml). Header-only, so the experiment loader can fill it.

namespace jamlab::analysis {

struct JamParameters {
  double perimeter = 120.0;      // m, of the loop (from circuit.perimeter in a run)
  double slow_speed = 0.1;       // m/s; slower robots may belong to a jam
  double cluster_gap = 5.0;      // m between the fronts of neighbouring slow robots in one jam
  int min_size = 2;              // robots
  double min_duration = 20.0;    // s a jam must last to count
  double stop_speed = 1e-3;      // m/s, for stop events
  double braking = 0.1;          // m/s², deceleration that starts a braking event
};

}  // namespace jamlab::analysis
