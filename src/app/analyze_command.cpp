#include "app/analyze_command.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <type_traits>

#include "analysis/jam_metrics.hpp"
#include "common/errors.hpp"
#include "output/summary.hpp"

namespace jamlab::app {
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
  const std::optional<output::RunSummary> summary = output::readSummary(trajectory.parent_path());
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

int analyzeTrajectory(const AnalyzeRequest& request) {
  const FileAnalysis analyzed = analyzeFile(request);
  if (request.as_json) {
    nlohmann::ordered_json json = toJson(analyzed);
    json["perimeter"] = analyzed.parameters.perimeter;  // m: as given, or inferred (scripts/plot_tracks.py reads it)
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  const analysis::JamMetrics& m = analyzed.metrics;
  fmt::print("{}: loop {} m{}, {:.1f} robots/km\n", request.trajectory.string(), analyzed.parameters.perimeter,
             analyzed.perimeter_inferred ? " (inferred from the robots passing s = 0)" : "", m.density);
  fmt::print("  jams: {}", m.jams.size());
  if (m.jam_present) fmt::print(", front speed {:.3f} m/s ({:.2f} km/h)", m.jam_front_speed, m.jam_front_speed * 3.6);
  fmt::print(", {:.1f}% of robot-steps jammed\n", 100.0 * m.jammed_fraction);
  for (const analysis::Jam& j : m.jams) {
    fmt::print("    {:.0f}-{:.0f} s, up to {} robots, front {:.3f} m/s\n", j.start, j.end, j.max_size, j.front_speed);
  }
  fmt::print("  speed: mean {:.3f} m/s, standard deviation {:.3f} m/s\n", m.mean_speed, m.speed_stddev);
  fmt::print("  events: {} stops, {} brakings\n", m.stop_events, m.braking_events);
  fmt::print("  throughput {:.1f} robots/h past s = 0; flow {:.1f} robots/h at {:.1f} robots/km\n", m.throughput, m.flow,
             m.density);
  for (const auto& [group, g] : analyzed.groups) {
    fmt::print("  group {}: speed mean {:.3f} m/s, standard deviation {:.3f} m/s; {} stops, {} brakings; throughput "
               "{:.1f} robots/h\n",
               group, g.mean_speed, g.speed_stddev, g.stop_events, g.braking_events, g.throughput);
  }
  return 0;
}

}  // namespace jamlab::app
