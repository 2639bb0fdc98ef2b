#include "app/analyze_command.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "analysis/jam_metrics.hpp"

namespace jamlab::app {

int analyzeTrajectory(const output::AnalyzeRequest& request, bool as_json) {
  const output::FileAnalysis analyzed = output::analyzeFile(request);
  if (as_json) {
    nlohmann::ordered_json json = output::toJson(analyzed);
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
