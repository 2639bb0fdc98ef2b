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
  // Kind plugin: the library, absolute (resolved against the directory of the file that names it).
  std::filesystem::path library;
  // Kind python: the script (absolute, resolved likewise) and the class in it.
  std::filesystem::path python_script;
  std::string python_class;
  // The [law] table as written (`law.<name> = number`): a user law's own parameters, each
  // checked against the ones the law declares when it is loaded.
  std::map<std::string, double> parameters;

  bool drivenBySumo() const { return kind == Kind::sumo; }
  // A law of the user's (plugin, python): the controls that take a [law] table.
  bool userLaw() const { return kind == Kind::plugin || kind == Kind::python; }
  // The file of a user law (the library or the script); empty for the others.
  const std::filesystem::path& userLawFile() const;
  // As the experiment file writes it: "acc1", "sumo:IDM", "plugin:<absolute file>",
  // "python:<absolute file>:<class>".
  std::string name() const;
};

// A control as the run takes it (config::Experiment::law, and each fleet's), derived by the
// loader from the choice as written: `parameters` are the [law] table that applies to it.
struct ResolvedLaw : LawChoice {
  // The names of a [law] table the experiment's files gave, left out of `parameters` because an
  // override (`--set`, a sweep's axis) named this control, which takes no parameters: what the
  // run's warning lists (config::ineffectiveSettings). A user law and another control can so be
  // swept over one experiment file.
  std::vector<std::string> left_out;
  // A user law's file's SHA-256 when the experiment was loaded (hex; empty for the other
  // controls): summary.json records it, so a sweep redoes a run whose law changed, and a
  // plugin is refused if its library changed before it is loaded.
  std::string sha256;
};

// SUMO's car-following models a circuit can run instead of jamlab's laws (carFollowModel).
inline constexpr const char* kSumoModels[] = {"Krauss", "IDM", "EIDM", "ACC", "CACC", "W99"};

// Reads `text` into `choice` (kind and what names the law; parameters untouched). A library's
// or script's relative path resolves against `base`. Returns the problem, one sentence, when
// `text` names no control.
std::optional<std::string> parseLawChoice(std::string_view text, LawChoice& choice,
                                          const std::filesystem::path& base = {});

}  // namespace jamlab::config
