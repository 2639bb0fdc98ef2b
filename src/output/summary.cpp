#include "output/summary.hpp"

#include <fmt/format.h>

#include <fstream>

#include "common/errors.hpp"

#ifndef JAMLAB_VERSION
#error "JAMLAB_VERSION must be defined"
#endif

namespace jamlab::output {

nlohmann::ordered_json runSummary(const config::Experiment& experiment, const std::string& sumo_version,
                                  const std::string& sumo_library, nlohmann::ordered_json results) {
  nlohmann::ordered_json summary;
  summary["jamlab_version"] = JAMLAB_VERSION;
  summary["sumo_version"] = sumo_version;
  summary["sumo_library"] = sumo_library;
  summary["experiment"] = experiment.source.string();
  summary["seed"] = experiment.run.seed;
  summary["configuration"] = config::resolvedConfiguration(experiment);
  summary["results"] = std::move(results);
  return summary;
}

void writeJson(const std::filesystem::path& path, const nlohmann::ordered_json& json) {
  std::ofstream out(path);
  out << json.dump(2) << '\n';
  out.close();
  if (!out) throw SimulationError(fmt::format("cannot write {}", path.string()));
}

}  // namespace jamlab::output
