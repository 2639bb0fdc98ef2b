#pragma once
// A user law in a shared library behind the SpeedLaw interface: loaded with dlopen, checked
// against jamlab's C ABI (include/jamlab/law_plugin.h), one instance per run.

#include <filesystem>
#include <string>
#include <vector>

#include "config/law_choice.hpp"
#include "config/law_context.hpp"
#include "control/speed_law.hpp"
#include "jamlab/law_plugin.h"

namespace jamlab::laws {

class PluginLaw final : public control::SpeedLaw {
 public:
  // Loads `choice.library` (resolved, with the digest the experiment loader took of it) and
  // creates an instance with the context's step length and speed limit and the choice's
  // [law] table. Throws InputError, one line naming the library, when the file
  // cannot be loaded, a function is missing, the ABI version differs, the library changed
  // since the experiment was loaded, a [law] key is not a declared parameter, or create
  // returns an error.
  PluginLaw(const config::ResolvedLaw& choice, const config::LawContext& context);
  ~PluginLaw() override;
  PluginLaw(const PluginLaw&) = delete;
  PluginLaw& operator=(const PluginLaw&) = delete;

  // Throws SimulationError naming the library, the time and the law's message when its
  // decide returns an error.
  void decide(const control::Observations& observations, control::Decisions& decisions) override;
  std::string name() const override { return "plugin:" + library_.string(); }

  // The parameters the library declares, in its order.
  const std::vector<jamlab_law_parameter>& declaredParameters() const { return declared_; }

 private:
  std::filesystem::path library_;
  void* handle_ = nullptr;  // dlopen's
  decltype(&jamlab_law_decide) decide_ = nullptr;
  decltype(&jamlab_law_destroy) destroy_ = nullptr;
  void* instance_ = nullptr;
  std::vector<jamlab_law_parameter> declared_;
};

}  // namespace jamlab::laws
