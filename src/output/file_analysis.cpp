#include "output/file_analysis.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <type_traits>

#include "analysis/jam_metrics.hpp"
#include "common/errors.hpp"
#include "output/summary.hpp"

namespace jamlab::output {
namespace {

namespace fs = std::filesystem;

// The [jam] table and the loop's perimeter from the summary.json beside a trajectory, if
// there is one (the run's own definition of a jam); the defaults and no perimeter otherwise.
struct RunDefinition {
  analysis::JamParameters jam;
  std::optional<double> perimeter;  // m
};

RunDefinition definitionBeside(const fs::path& trajectory) {
  RunDefinition d;
  const std::optional<RunSummary> summary = readSummary(trajectory.parent_path());
  if (!summary) return d;
  const nlohmann::json configuration(summary->configuration);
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
  analysis::JamParameters& parameters = result.parameters;
  parameters = beside.jam;
  parameters.slow_speed = request.slow_speed.value_or(parameters.slow_speed);
  parameters.cluster_gap = request.cluster_gap.value_or(parameters.cluster_gap);
  parameters.min_duration = request.min_duration.value_or(parameters.min_duration);
  parameters.min_size = request.min_size.value_or(parameters.min_size);
  parameters.braking = request.braking.value_or(parameters.braking);
  if (request.from && request.until && *request.from > *request.until) {
    throw InputError(fmt::format("--from {} s is after --until {} s", *request.from, *request.until));
  }
  const analysis::Trajectory whole = analysis::readTrajectory(trajectory);
  const std::optional<double> perimeter = request.perimeter ? request.perimeter : beside.perimeter;
  result.perimeter_inferred = !perimeter;
  try {
    parameters.perimeter = analysis::checkedPerimeter(
        whole, perimeter, request.perimeter ? "--perimeter" : "circuit.perimeter of the summary.json beside it");
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", trajectory.string(), error.what()));
  }
  const analysis::Trajectory data = analysis::timeWindow(whole, request.from, request.until);
  if (data.steps.empty()) {
    throw InputError(fmt::format("{}: no rows between {} and {} (the trajectory covers {} to {} s)",
                                 trajectory.string(), request.from ? fmt::format("{} s", *request.from) : "the start",
                                 request.until ? fmt::format("{} s", *request.until) : "the end", whole.times.front(),
                                 whole.times.back()));
  }
  result.metrics = analysis::analyze(data, parameters);
  result.groups = analysis::analyzeGroups(data, parameters);
  return result;
}

nlohmann::ordered_json toJson(const FileAnalysis& analysis) {
  nlohmann::ordered_json json = analysis::toJson(analysis.metrics);
  for (const auto& [group, metrics] : analysis.groups) json["groups"][group] = analysis::toJson(metrics);
  return json;
}

}  // namespace jamlab::output
