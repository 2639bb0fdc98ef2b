#pragma once
// A run's summary.json in tests, read by its one reader (output::readSummary) and handed back
// as the file holds it (output::toJson), so that the tests check what jamlab reads back.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "output/summary.hpp"

namespace jamlab::testing {

// The summary of the run in `run_directory`; throws std::runtime_error (the test fails) if it
// has none that jamlab reads.
inline nlohmann::json readRunSummary(const std::filesystem::path& run_directory) {
  const std::optional<output::RunSummary> summary = output::readSummary(run_directory);
  if (!summary) throw std::runtime_error(output::summaryPath(run_directory).string() + ": no summary jamlab reads");
  return nlohmann::json(output::toJson(*summary));
}

}  // namespace jamlab::testing
