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

nlohmann::ordered_json runSummary(const config::Experiment& experiment, const std::string& sumo_version,
                                  const std::string& sumo_library, nlohmann::ordered_json results) {
  nlohmann::ordered_json summary;
  summary["jamlab_version"] = jamlabVersion();
  summary["jamlab_build"] = jamlabBuild();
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
