#pragma once
// summary.json (docs/file-formats.md): the resolved configuration, the versions, the seed and the
// results of one run. RunSummary is its one writer and its one reader.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "config/experiment.hpp"

namespace jamlab::output {

// jamlab's version (the project's), and its build: the GNU build-id in hex of the binary this
// code is linked into (the jamlab program, or the Python module), a hash the linker takes over
// the whole binary, so any rebuilt code changes it (empty if the binary carries none).
std::string jamlabVersion();
std::string jamlabBuild();

// One run's summary.json, its keys in the file's order.
struct RunSummary {
  std::string jamlab_version;
  std::string jamlab_build;
  std::string sumo_version;
  std::string sumo_library;  // how SUMO ran: "libsumo" (in-process) or "libtraci/sumo-gui" (live view)
  std::string experiment;    // the experiment file as given
  std::uint64_t seed = 0;
  nlohmann::ordered_json configuration;  // config::resolvedConfiguration
  nlohmann::ordered_json results;        // status, error, the scenario's results, warnings, wall_time

  // results.status is "completed".
  bool completed() const;
  // results.error: why a failed run failed; empty if none.
  std::string error() const;
};

// The summary of a run of `experiment` made by this binary.
RunSummary runSummary(const config::Experiment& experiment, const std::string& sumo_version,
                      const std::string& sumo_library, nlohmann::ordered_json results);

// The summary as summary.json holds it, its keys in the file's order (what writeSummary writes,
// and what the Python package reads a summary as).
nlohmann::ordered_json toJson(const RunSummary& summary);

// `run_directory`/summary.json; throws SimulationError if it cannot be written.
std::filesystem::path summaryPath(const std::filesystem::path& run_directory);
void writeSummary(const std::filesystem::path& run_directory, const RunSummary& summary);

// Reads `run_directory`/summary.json: nullopt if there is none, or if it is not one jamlab
// wrote (not JSON, or without the configuration and results objects).
std::optional<RunSummary> readSummary(const std::filesystem::path& run_directory);

}  // namespace jamlab::output
