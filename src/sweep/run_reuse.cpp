#include "sweep/run_reuse.hpp"

#include <fmt/format.h>

#include <optional>
#include <vector>

#include "output/summary.hpp"
#include "sumo/session.hpp"

namespace jamlab::sweep {
namespace {

// The dotted keys at which two configurations differ, in the order of `now`.
void differingKeys(const nlohmann::json& before, const nlohmann::json& now, const std::string& prefix,
                   std::vector<std::string>& keys) {
  if (before.is_object() && now.is_object()) {
    for (const auto& [key, value] : now.items()) {
      const std::string dotted = prefix.empty() ? key : prefix + "." + key;
      if (!before.contains(key)) {
        keys.push_back(dotted);
      } else {
        differingKeys(before.at(key), value, dotted, keys);
      }
    }
    for (const auto& [key, value] : before.items()) {
      if (!now.contains(key)) keys.push_back(prefix.empty() ? key : prefix + "." + key);
    }
  } else if (before != now) {
    keys.push_back(prefix);
  }
}

}  // namespace

RunIdentity identityNow(const config::Experiment& experiment) {
  // Through JSON text and back, so that it compares with what summary.json read back holds
  // (an infinite duration, say, is written as text).
  return {nlohmann::json::parse(config::resolvedConfiguration(experiment).dump()), output::jamlabVersion(),
          output::jamlabBuild(), sumo::version()};
}

ReuseVerdict mayReuse(const std::filesystem::path& run_directory, const RunIdentity& now) {
  if (!std::filesystem::exists(output::summaryPath(run_directory))) return {false, "not finished"};
  const std::optional<output::RunSummary> summary = output::readSummary(run_directory);
  if (!summary) return {false, "summary.json unreadable"};
  if (summary->jamlab_version != now.jamlab_version) return {false, "jamlab version changed"};
  if (now.jamlab_build.empty() || summary->jamlab_build != now.jamlab_build) return {false, "jamlab rebuilt"};
  if (summary->sumo_version != now.sumo_version) return {false, "SUMO version changed"};
  std::vector<std::string> keys;
  differingKeys(nlohmann::json(summary->configuration), now.configuration, "", keys);
  if (!keys.empty()) {
    std::string listed = keys.front();
    for (std::size_t k = 1; k < keys.size() && k < 3; ++k) listed += ", " + keys[k];
    if (keys.size() > 3) listed += ", ...";
    return {false, "configuration changed: " + listed};
  }
  return {true, {}};
}

}  // namespace jamlab::sweep
