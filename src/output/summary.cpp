#include "output/summary.hpp"

#include <fmt/format.h>

#include <elf.h>
#include <link.h>

#include <cstdint>
#include <cstring>
#include <fstream>

#include "common/errors.hpp"

#ifndef JAMLAB_VERSION
#error "JAMLAB_VERSION must be defined"
#endif

namespace jamlab::output {

std::string jamlabVersion() { return JAMLAB_VERSION; }

namespace {

// The GNU build-id among an object's mapped notes, in hex; empty if it has none.
std::string buildIdOf(const dl_phdr_info& object) {
  std::string hex;
  for (int k = 0; k < object.dlpi_phnum; ++k) {
    const auto& segment = object.dlpi_phdr[k];
    if (segment.p_type != PT_NOTE) continue;
    const auto* at = reinterpret_cast<const unsigned char*>(object.dlpi_addr + segment.p_vaddr);
    const auto* end = at + segment.p_memsz;
    while (at + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) note;
      std::memcpy(&note, at, sizeof note);
      const auto* name = at + sizeof note;
      const auto* desc = name + ((note.n_namesz + 3) & ~3u);
      if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
        for (std::size_t b = 0; b < note.n_descsz; ++b) hex += fmt::format("{:02x}", desc[b]);
        return hex;
      }
      at = desc + ((note.n_descsz + 3) & ~3u);
    }
  }
  return hex;
}

// Whether `address` lies in one of the object's loaded segments.
bool holds(const dl_phdr_info& object, std::uintptr_t address) {
  for (int k = 0; k < object.dlpi_phnum; ++k) {
    const auto& segment = object.dlpi_phdr[k];
    const std::uintptr_t start = object.dlpi_addr + segment.p_vaddr;
    if (segment.p_type == PT_LOAD && address >= start && address < start + segment.p_memsz) return true;
  }
  return false;
}

}  // namespace

std::string jamlabBuild() {
  static const std::string build = [] {
    // The object this code is linked into: the jamlab program, or the jamlab Python module
    // inside python3. Its notes are mapped in memory, so this holds even once the file on
    // disk is replaced by a rebuild.
    struct Search {
      std::uintptr_t address;
      std::string id;
    } search{reinterpret_cast<std::uintptr_t>(&buildIdOf), {}};
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void* out) {
          auto& s = *static_cast<Search*>(out);
          if (!holds(*info, s.address)) return 0;
          s.id = buildIdOf(*info);
          return 1;
        },
        &search);
    return search.id;
  }();
  return build;
}

bool RunSummary::completed() const {
  return results.is_object() && results.contains("status") && results["status"] == "completed";
}

std::string RunSummary::error() const {
  return results.is_object() && results.contains("error") && results["error"].is_string()
             ? results["error"].get<std::string>()
             : std::string();
}

RunSummary runSummary(const config::Experiment& experiment, const std::string& sumo_version,
                      const std::string& sumo_library, nlohmann::ordered_json results) {
  return {jamlabVersion(), jamlabBuild(),      sumo_version, sumo_library, experiment.source.string(),
          experiment.run.seed, config::resolvedConfiguration(experiment), std::move(results)};
}

std::filesystem::path summaryPath(const std::filesystem::path& run_directory) { return run_directory / "summary.json"; }

nlohmann::ordered_json toJson(const RunSummary& summary) {
  nlohmann::ordered_json json;
  json["jamlab_version"] = summary.jamlab_version;
  json["jamlab_build"] = summary.jamlab_build;
  json["sumo_version"] = summary.sumo_version;
  json["sumo_library"] = summary.sumo_library;
  json["experiment"] = summary.experiment;
  json["seed"] = summary.seed;
  json["configuration"] = summary.configuration;
  json["results"] = summary.results;
  return json;
}

void writeSummary(const std::filesystem::path& run_directory, const RunSummary& summary) {
  const std::filesystem::path path = summaryPath(run_directory);
  std::ofstream out(path);
  out << toJson(summary).dump(2) << '\n';
  out.close();
  if (!out) throw SimulationError(fmt::format("cannot write {}", path.string()));
}

std::optional<RunSummary> readSummary(const std::filesystem::path& run_directory) {
  std::ifstream in(summaryPath(run_directory));
  if (!in) return std::nullopt;
  const auto json = nlohmann::ordered_json::parse(in, nullptr, false);
  if (!json.is_object() || !json.contains("configuration") || !json["configuration"].is_object() ||
      !json.contains("results") || !json["results"].is_object()) {
    return std::nullopt;
  }
  const auto text = [&](const char* key) {
    return json.contains(key) && json[key].is_string() ? json[key].get<std::string>() : std::string();
  };
  RunSummary summary{text("jamlab_version"), text("jamlab_build"), text("sumo_version"), text("sumo_library"),
                     text("experiment"),     0,                    json["configuration"], json["results"]};
  if (json.contains("seed") && json["seed"].is_number_unsigned()) summary.seed = json["seed"].get<std::uint64_t>();
  return summary;
}

}  // namespace jamlab::output
