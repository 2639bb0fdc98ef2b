#pragma once
// What `jamlab analyze TRAJECTORY` and the Python module's jamlab.analyze compute: the jam
// metrics of any trajectories.csv, in a time window, with the run's own definition of a jam
// (from the summary.json beside it) unless told otherwise. Over files alone, without SUMO.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/jam_metrics.hpp"

namespace jamlab::output {

// What `jamlab analyze` was told; unset options come from the run.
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
};

struct FileAnalysis {
  analysis::JamParameters parameters;  // as applied, the perimeter checked against the data
  bool perimeter_inferred = false;     // neither given nor beside the file: implied by the data
  analysis::JamMetrics metrics;
  std::vector<std::pair<std::string, analysis::JamMetrics>> groups;
};

// The metrics. Throws InputError naming the file for a trajectory it cannot
// read, a perimeter the data contradict, or a window after its end or without rows.
FileAnalysis analyzeFile(const AnalyzeRequest& request);

// The metrics as `jamlab analyze --json` prints them, groups included.
nlohmann::ordered_json toJson(const FileAnalysis& analysis);

}  // namespace jamlab::output
