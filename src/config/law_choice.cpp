#include "config/law_choice.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace jamlab::config {

std::string LawChoice::name() const {
  switch (kind) {
    case Kind::builtin: return std::string(control::lawName(law));
    case Kind::sumo: return "sumo:" + sumo_model;
    case Kind::plugin: return "plugin:" + library.string();
    case Kind::python: return "python:" + python_script.string() + ":" + python_class;
  }
  return "?";
}

const std::filesystem::path& LawChoice::userLawFile() const {
  static const std::filesystem::path none;
  if (kind == Kind::plugin) return library;
  return kind == Kind::python ? python_script : none;
}

namespace {

bool isPythonIdentifier(std::string_view name) {
  const auto letter = [](char c) { return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || !letter(name.front())) return false;
  for (char c : name) {
    if (!letter(c) && !digit(c)) return false;
  }
  return true;
}

// "python:<file>:<class>"; the class follows the last ':' (a class name holds none).
std::optional<std::string> parsePythonLaw(std::string_view text, LawChoice& choice, const std::filesystem::path& base) {
  const std::string_view rest = text.substr(std::string_view("python:").size());
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos || colon == 0) {
    return fmt::format("'{}' names no class: write python:<file.py>:<ClassName>", text);
  }
  const std::string_view class_name = rest.substr(colon + 1);
  if (!isPythonIdentifier(class_name)) {
    return fmt::format("'{}': '{}' is not a Python class name (python:<file.py>:<ClassName>)", text, class_name);
  }
  choice.kind = LawChoice::Kind::python;
  choice.python_script = std::filesystem::absolute(base / std::filesystem::path(rest.substr(0, colon))).lexically_normal();
  choice.python_class = std::string(class_name);
  choice.sumo_model.clear();
  return std::nullopt;
}

// "plugin:<file>".
std::optional<std::string> parsePluginLaw(std::string_view text, LawChoice& choice, const std::filesystem::path& base) {
  const std::string_view library = text.substr(std::string_view("plugin:").size());
  if (library.empty()) return "plugin: names no library (plugin:<file>, e.g. plugin:laws/follower_stopper.so)";
  choice.kind = LawChoice::Kind::plugin;
  choice.library = std::filesystem::absolute(base / std::filesystem::path(library)).lexically_normal();
  choice.sumo_model.clear();
  return std::nullopt;
}

}  // namespace

std::optional<std::string> parseLawChoice(std::string_view text, LawChoice& choice, const std::filesystem::path& base) {
  constexpr std::string_view kSumoPrefix = "sumo:";
  if (text.substr(0, std::string_view("python:").size()) == "python:") return parsePythonLaw(text, choice, base);
  if (text.substr(0, std::string_view("plugin:").size()) == "plugin:") return parsePluginLaw(text, choice, base);
  if (text.substr(0, kSumoPrefix.size()) == kSumoPrefix) {
    const std::string_view model = text.substr(kSumoPrefix.size());
    for (const char* known : kSumoModels) {
      if (model == known) {
        choice.kind = LawChoice::Kind::sumo;
        choice.sumo_model = known;
        return std::nullopt;
      }
    }
    return fmt::format("unknown SUMO model '{}' (known: {})", model, fmt::join(kSumoModels, ", "));
  }
  control::Law law{};
  if (!control::parseLaw(text, law)) {
    return fmt::format("unknown control '{}' (known: previous, acc1, acc2, sumo:<model>, plugin:<file>, python:<file.py>:<class>)", text);
  }
  choice.kind = LawChoice::Kind::builtin;
  choice.law = law;
  choice.sumo_model.clear();
  return std::nullopt;
}

}  // namespace jamlab::config
