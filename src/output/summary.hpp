#pragma once
// summary.json (docs/file-formats.md): the resolved configuration, the versions, the seed and the
// results of one run.

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "config/experiment.hpp"

namespace jamlab::output {

// jamlab's version (the project's), and its build: the GNU build-id in hex of the binary this
// code is linked into (the jamlab program, or the Python module), a hash the linker takes over
// the whole binary, so any rebuilt code changes it (empty if the binary carries none).
std::string jamlabVersion();
std::string jamlabBuild();

// sumo_library: how SUMO ran, "libsumo" (in-process) or "libtraci/sumo-gui" (live view).
nlohmann::ordered_json runSummary(const config::Experiment& experiment, const std::string& sumo_version,
                                  const std::string& sumo_library, nlohmann::ordered_json results);

void writeJson(const std::filesystem::path& path, const nlohmann::ordered_json& json);

}  // namespace jamlab::output
