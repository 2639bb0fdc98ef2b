#pragma once
// `jamlab analyze TRAJECTORY`: the jam metrics of any trajectories.csv, in a time window, with
// the run's own definition of a jam (from the summary.json beside it) unless told otherwise.

#include <filesystem>
#include <optional>

namespace jamlab::app {

// What `jamlab analyze` was told on its command line; unset options come from the run.
struct AnalyzeRequest {
  std::filesystem::path trajectory;
  std::optional<double> perimeter;
  std::optional<double> slow_speed;
  std::optional<double> cluster_gap;
  std::optional<double> min_duration;
  std::optional<int> min_size;
  std::optional<double> from;   // s, the window's first time
  std::optional<double> until;  // s, its last
  std::optional<double> braking;
  bool as_json = false;
};

// Prints the metrics (as text, or as JSON); 0. Throws InputError for a trajectory it cannot
// read or a window without rows.
int analyzeTrajectory(const AnalyzeRequest& request);

}  // namespace jamlab::app
