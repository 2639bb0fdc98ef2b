#include "analysis/analyze_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <type_traits>

#include "common/errors.hpp"

namespace jamlab::analysis {
namespace {

namespace fs = std::filesystem;

// The [jam] table and the loop's perimeter from the summary.json beside a trajectory, if
// there is one (the run's own definition of a jam); the defaults and no perimeter otherwise.
struct RunDefinition {
  JamParameters jam;
  std::optional<double> perimeter;  // m
};

RunDefinition definitionBeside(const fs::path& trajectory) {
  RunDefinition d;
  std::ifstream in(trajectory.parent_path() / "summary.json");
  if (!in) return d;
  const auto summary = nlohmann::json::parse(in, nullptr, false);
  if (!summary.is_object() || !summary.contains("configuration") || !summary.at("configuration").is_object()) return d;
  const auto& configuration = summary.at("configuration");
  const auto take = [](const nlohmann::json& table, const char* key, auto& field) {
    if (table.is_object() && table.contains(key) && table[key].is_number()) {
      field = table[key].get<std::remove_reference_t<decltype(field)>>();
    }
  };
  const auto circuit = configuration.value("circuit", nlohmann::json());
  if (circuit.is_object() && circuit.contains("perimeter") && circuit["perimeter"].is_number()) {
    d.perimeter = circuit["perimeter"].get<double>();
  }
  const auto jam = configuration.value("jam", nlohmann::json());
  take(jam, "slow_speed", d.jam.slow_speed);
  take(jam, "cluster_gap", d.jam.cluster_gap);
  take(jam, "min_size", d.jam.min_size);
  take(jam, "min_duration", d.jam.min_duration);
  take(jam, "stop_speed", d.jam.stop_speed);
  take(jam, "braking", d.jam.braking);
  return d;
}

}  // namespace

FileAnalysis analyzeFile(const AnalyzeRequest& request) {
  const fs::path& trajectory = request.trajectory;
  const RunDefinition beside = definitionBeside(trajectory);
  FileAnalysis result;
  JamParameters& parameters = result.parameters;
  parameters = beside.jam;
  parameters.slow_speed = request.slow_speed.value_or(parameters.slow_speed);
  parameters.cluster_gap = request.cluster_gap.value_or(parameters.cluster_gap);
  parameters.min_duration = request.min_duration.value_or(parameters.min_duration);
  parameters.min_size = request.min_size.value_or(parameters.min_size);
  parameters.braking = request.braking.value_or(parameters.braking);
  if (request.from && request.until && *request.from > *request.until) {
    throw InputError(fmt::format("--from {} s is after --until {} s", *request.from, *request.until));
  }
  const Trajectory whole = readTrajectory(trajectory);
  const std::optional<double> perimeter = request.perimeter ? request.perimeter : beside.perimeter;
  result.perimeter_inferred = !perimeter;
  try {
    parameters.perimeter = checkedPerimeter(
        whole, perimeter, request.perimeter ? "--perimeter" : "circuit.perimeter of the summary.json beside it");
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", trajectory.string(), error.what()));
  }
  const Trajectory data = timeWindow(whole, request.from, request.until);
  if (data.steps.empty()) {
    throw InputError(fmt::format("{}: no rows between {} and {} (the trajectory covers {} to {} s)",
                                 trajectory.string(), request.from ? fmt::format("{} s", *request.from) : "the start",
                                 request.until ? fmt::format("{} s", *request.until) : "the end", whole.times.front(),
                                 whole.times.back()));
  }
  result.metrics = analyze(data, parameters);
  result.groups = analyzeGroups(data, parameters);
  return result;
}

nlohmann::ordered_json toJson(const FileAnalysis& analysis) {
  nlohmann::ordered_json json = toJson(analysis.metrics);
  for (const auto& [group, metrics] : analysis.groups) json["groups"][group] = toJson(metrics);
  return json;
}

}  // namespace jamlab::analysis
