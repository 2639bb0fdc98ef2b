#pragma once
// `jamlab analyze` and the Python module's jamlab.analyze: the jam metrics of a trajectory
// file, with what counts as a jam taken from the summary.json beside it (the run's own [jam]
// table and loop), each value overridable.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/jam_metrics.hpp"

namespace jamlab::analysis {

// What the caller says; unset values come from the run beside the file, else the defaults.
struct AnalyzeRequest {
  std::filesystem::path trajectory;
  std::optional<double> perimeter;  // m
  std::optional<double> slow_speed;
  std::optional<double> cluster_gap;
  std::optional<double> min_duration;
  std::optional<int> min_size;
  std::optional<double> braking;
  std::optional<double> from;   // s, the window's first time
  std::optional<double> until;  // s, its last
};

struct FileAnalysis {
  JamParameters parameters;  // as applied, the perimeter checked against the data
  bool perimeter_inferred = false;  // neither given nor beside the file: implied by the data
  JamMetrics metrics;
  std::vector<std::pair<std::string, JamMetrics>> groups;
};

// Throws InputError naming the file for a trajectory that cannot be read, a perimeter the
// data contradict, a window after its end or empty.
FileAnalysis analyzeFile(const AnalyzeRequest& request);

// The metrics as `jamlab analyze --json` prints them, groups included.
nlohmann::ordered_json toJson(const FileAnalysis& analysis);

}  // namespace jamlab::analysis
