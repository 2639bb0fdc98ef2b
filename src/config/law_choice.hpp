#pragma once
// What drives a group of vehicles (`control = "..."`): one of jamlab's built-in laws, SUMO's
// own car-following model, or a law of the user's, with the parameters of its [law] table.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/control_law.hpp"

namespace jamlab::config {

struct LawChoice {
  enum class Kind {
    builtin,  // "previous", "acc1", "acc2": the paper's controls
    sumo,     // "sumo:<model>": SUMO's model drives, jamlab sends no speed
    plugin,   // "plugin:<file>": a user law in a shared library (include/jamlab/law_plugin.h)
    python,   // "python:<file>:<class>": a Python class's decide() (src/laws/python_law.hpp)
  };
  Kind kind = Kind::builtin;
  control::Law law = control::Law::acc1;  // kind builtin
  std::string sumo_model;                 // kind sumo: one of kSumoModels
  // Kind plugin: the library, absolute (resolved against the directory of the file that names
  // it), and the SHA-256 of its bytes when the experiment was loaded (hex; summary.json records
  // both, so a sweep redoes a run whose library changed).
  std::filesystem::path library;
  std::string library_sha256;
  // Kind python: the script (absolute, resolved likewise), the class in it, and the SHA-256 of
  // the script's bytes when the experiment was loaded, recorded for the same reason.
  std::filesystem::path python_script;
  std::string python_class;
  std::string python_script_sha256;
  // The [law] table (`law.<name> = number`): a user law's own parameters, each checked
  // against the ones the law declares when it is loaded.
  std::map<std::string, double> parameters;
  // The names of a [law] table the experiment's files gave, left out because an override
  // (`--set`, a sweep's axis) named this control, which takes no parameters: what the run's
  // warning lists (config::ineffectiveSettings). A user law and another control can so be
  // swept over one experiment file.
  std::vector<std::string> left_out;

  bool drivenBySumo() const { return kind == Kind::sumo; }
  // A law of the user's (plugin, python): the controls that take a [law] table.
  bool userLaw() const { return kind == Kind::plugin || kind == Kind::python; }
  // Moves the [law] table's names into left_out and clears it.
  void leaveOutParameters();
  // As the experiment file writes it: "acc1", "sumo:IDM", "plugin:<absolute file>",
  // "python:<absolute file>:<class>".
  std::string name() const;
};

// SUMO's car-following models a circuit can run instead of jamlab's laws (carFollowModel).
inline constexpr const char* kSumoModels[] = {"Krauss", "IDM", "EIDM", "ACC", "CACC", "W99"};

// Reads `text` into `choice` (kind and what names the law; parameters untouched). A library's
// or script's relative path resolves against `base`. Returns the problem, one sentence, when
// `text` names no control.
std::optional<std::string> parseLawChoice(std::string_view text, LawChoice& choice,
                                          const std::filesystem::path& base = {});

}  // namespace jamlab::config
