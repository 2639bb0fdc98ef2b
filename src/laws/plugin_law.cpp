#include "laws/plugin_law.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "common/errors.hpp"
#include "common/format_time.hpp"
#include "config/file_digest.hpp"

namespace jamlab::laws {
namespace {

static_assert(std::is_same_v<int, std::int32_t>, "Eigen's ArrayXi is handed to the C ABI as int32_t");

// The message a library wrote, cut at the buffer's end should it have left no NUL.
std::string messageOf(std::array<char, JAMLAB_LAW_MESSAGE_SIZE>& buffer) {
  buffer.back() = '\0';
  return buffer[0] != '\0' ? std::string(buffer.data()) : std::string("(the library gave no message)");
}

// A library stays mapped in a process once loaded (dlopen of the same path hands back the
// same code even after the file was rebuilt), so a second run of this process with the file
// changed would run the old code under the new digest: refused. Path -> digest at first load.
void checkSameAsLoadedBefore(const std::filesystem::path& library, const std::string& sha256) {
  static std::mutex guard;
  static std::map<std::filesystem::path, std::string> loaded;
  const std::lock_guard lock(guard);
  const auto [it, first] = loaded.emplace(library, sha256);
  if (!first && it->second != sha256) {
    throw InputError(fmt::format("plugin {}: the library changed since this process loaded it (a process cannot "
                                 "reload a library; run again)",
                                 library.string()));
  }
}

}  // namespace

PluginLaw::PluginLaw(const config::ResolvedLaw& choice, const config::LawContext& context) : library_(choice.library) {
  const std::string lib = library_.string();
  const auto fail = [&](const std::string& problem) { throw InputError(fmt::format("plugin {}: {}", lib, problem)); };

  // The digest summary.json records is that of the file loaded now.
  if (choice.sha256.empty()) {
    throw std::logic_error("PluginLaw: the choice of " + lib + " carries no digest (the experiment loader takes it)");
  }
  const std::string sha256 = config::sha256OfFile(library_);
  if (sha256 != choice.sha256) {
    fail("the library changed since the experiment was loaded (rebuilt during the run?); run again");
  }
  checkSameAsLoadedBefore(library_, sha256);

  handle_ = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) {
    const char* why = dlerror();
    fail(fmt::format("cannot load the library: {}", why ? why : "dlopen failed"));
  }
  try {
    const auto symbol = [&](const char* name) {
      dlerror();
      void* address = dlsym(handle_, name);
      if (!address) fail(fmt::format("the library exports no {}() (include/jamlab/law_plugin.h)", name));
      return address;
    };
    const auto abi_version = reinterpret_cast<decltype(&jamlab_law_abi_version)>(symbol("jamlab_law_abi_version"));
    if (const std::uint32_t version = abi_version(); version != JAMLAB_LAW_ABI_VERSION) {
      fail(fmt::format("the library was built for law ABI version {}, this jamlab speaks version {} (rebuild it "
                       "against this jamlab's include/jamlab/law_plugin.h)",
                       version, JAMLAB_LAW_ABI_VERSION));
    }
    const auto parameters = reinterpret_cast<decltype(&jamlab_law_parameters)>(symbol("jamlab_law_parameters"));
    const auto create = reinterpret_cast<decltype(&jamlab_law_create)>(symbol("jamlab_law_create"));
    decide_ = reinterpret_cast<decltype(decide_)>(symbol("jamlab_law_decide"));
    destroy_ = reinterpret_cast<decltype(destroy_)>(symbol("jamlab_law_destroy"));

    size_t count = 0;
    const jamlab_law_parameter* declared = parameters(&count);
    if (count > 0 && !declared) fail("jamlab_law_parameters() declared parameters but returned no array");
    for (size_t k = 0; k < count; ++k) {
      if (!declared[k].name || declared[k].name[0] == '\0') fail(fmt::format("declared parameter {} has no name", k));
      declared_.push_back(declared[k]);
    }

    std::vector<double> values;
    std::vector<std::string> names;
    for (const jamlab_law_parameter& p : declared_) {
      names.emplace_back(p.name);
      const auto given = choice.parameters.find(p.name);
      values.push_back(given != choice.parameters.end() ? given->second : p.default_value);
    }
    for (const auto& [key, value] : choice.parameters) {
      if (std::find(names.begin(), names.end(), key) == names.end()) {
        throw InputError(fmt::format("{}: law.{}: plugin {} declares no parameter '{}' (it declares: {})",
                                     context.source.string(), key, lib, key,
                                     names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
      }
    }

    const jamlab_law_setup setup{context.step_length, context.parameters.speed_limit, values.data(),
                                 values.size()};
    std::array<char, JAMLAB_LAW_MESSAGE_SIZE> message{};
    void* instance = nullptr;
    if (create(&setup, &instance, message.data(), message.size()) != JAMLAB_LAW_OK) {
      fail(fmt::format("create failed: {}", messageOf(message)));
    }
    if (!instance) fail("create returned no instance");
    instance_ = instance;
  } catch (...) {
    dlclose(handle_);
    throw;
  }
}

PluginLaw::~PluginLaw() {
  if (instance_) destroy_(instance_);
  dlclose(handle_);
}

void PluginLaw::decide(const control::Observations& o, control::Decisions& d) {
  const jamlab_law_step step{o.time,
                             o.step_length,
                             static_cast<size_t>(o.speed.size()),
                             o.speed.data(),
                             o.gap.data(),
                             o.leader_speed.data(),
                             o.leader.data(),
                             o.destination.data()};
  jamlab_law_decisions out{d.command.data(), d.mode.data(), d.damper.data(), d.stickiness.data()};
  std::array<char, JAMLAB_LAW_MESSAGE_SIZE> message{};
  int status = JAMLAB_LAW_ERROR;
  // A C++ law that lets an exception out through the C ABI breaks its contract; it fails the
  // run like a returned error rather than escaping the run loop.
  const auto thrown = [&](const std::string& what) {
    return SimulationError(fmt::format("plugin {}: decide threw a C++ exception at t = {} s (a law must return "
                                       "JAMLAB_LAW_ERROR with a message instead; docs/laws.md): {}",
                                       library_.string(), formatNumber(o.time), what));
  };
  try {
    status = decide_(instance_, &step, &out, message.data(), message.size());
  } catch (const std::exception& error) {
    throw thrown(error.what());
  } catch (...) {
    throw thrown("not a std::exception");
  }
  if (status != JAMLAB_LAW_OK) {
    throw SimulationError(fmt::format("plugin {}: decide failed at t = {} s: {}", library_.string(),
                                      formatNumber(o.time), messageOf(message)));
  }
}

}  // namespace jamlab::laws
