// The loader's entry points: an experiment file, the files it includes and the `--set`
// overrides, read key by key into what the user wrote (ExperimentSpec), then its fleets;
// resolve.cpp checks and resolves the whole.

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "config/key_table.hpp"
#include "config/loading.hpp"
#include "config/toml_input.hpp"

#ifndef JAMLAB_DATA_DIR
#error "JAMLAB_DATA_DIR must name the directory holding net/"
#endif

namespace jamlab::config {
namespace {

namespace fs = std::filesystem;

// Applies every leaf of a TOML table, tables flattened to dotted keys.
void applyTable(const toml::table& table, const std::string& prefix, const Origin& origin, ExperimentSpec& e,
                Origins& origins) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, key, origin, e, origins);
      continue;
    }
    applyKey(key, Value(node, origin, key), origin, e);
    origins[key] = origin.where;
  }
}

// Applies a file's `include` (one file or a list; paths relative to the file naming them)
// first, then the file's own keys, so the file's keys override what it includes. `chain`
// holds the files being read, to refuse an include cycle.
void applyFile(const toml::table& table, const Origin& origin, ExperimentSpec& e, Origins& origins,
               std::vector<fs::path>& chain, FleetInput& fleets) {
  if (const toml::node* include = table.get("include")) {
    const Value value(*include, origin, "include");
    const std::vector<std::string> names = include->is_array() ? value.texts() : std::vector<std::string>{value.text()};
    for (const std::string& name : names) {
      const fs::path file = fs::absolute(origin.base / name).lexically_normal();
      if (std::find(chain.begin(), chain.end(), file) != chain.end()) {
        value.fail(fmt::format("{} includes itself", file.string()));
      }
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) value.fail(fmt::format("no such file {}", file.string()));
      std::ifstream in(file, std::ios::binary);
      const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      if (!in && !in.eof()) value.fail(fmt::format("cannot read the file {}", file.string()));
      chain.push_back(file);
      applyFile(parseToml(text, file), Origin{file.string(), file.parent_path()}, e, origins, chain, fleets);
      chain.pop_back();
    }
  }
  for (const auto& [name, node] : table) {
    if (name.str() == "include") continue;
    const std::string key(name.str());
    if (key == "fleet") {
      // A file's fleets replace those of the files it includes, as its keys do.
      const auto* array = node.as_array();
      if (!array || !array->is_array_of_tables()) Value(node, origin, key).fail("expected [[fleet]] tables");
      fleets.tables.clear();
      for (const toml::node& fleet : *array) fleets.tables.emplace_back(*fleet.as_table(), origin);
      origins[key] = origin.where;
      continue;
    }
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, key, origin, e, origins);
      continue;
    }
    applyKey(key, Value(node, origin, key), origin, e);
    origins[key] = origin.where;
  }
}

toml::table parseOverride(const std::string& assignment, const Origin& origin) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(fmt::format("{}: expected key=value", origin.where));
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  toml::table wrapped;
  try {
    toml::table parsed = toml::parse("v = " + value);
    wrapped.insert("v", *parsed.get("v"));
  } catch (const toml::parse_error&) {
    wrapped.insert("v", value);  // a bare word: take it as a string
  }
  toml::table result;
  result.insert(key, *wrapped.get("v"));  // a dotted key stays one key, split below
  return result;
}

}  // namespace

Experiment loadExperiment(const fs::path& file, const std::vector<std::string>& overrides, const fs::path& override_base) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(fmt::format("{}: no such experiment file", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in && !in.eof()) throw InputError(fmt::format("{}: cannot read the experiment file", file.string()));
  return loadExperimentText(text, file, overrides, override_base);
}

Experiment loadExperimentText(std::string_view text, const fs::path& file, const std::vector<std::string>& overrides,
                              const fs::path& override_base) {
  ExperimentSpec e;
  e.source = file;
  e.name = file.stem().string();
  e.circuit.net = fs::path(JAMLAB_DATA_DIR) / "net" / "circuit.net.xml";
  e.plant.net = fs::path(JAMLAB_DATA_DIR) / "net" / "plant.net.xml";
  e.plant.stations = fs::path(JAMLAB_DATA_DIR) / "additional" / "plant.add.xml";

  const toml::table table = parseToml(text, file);
  const Origin from_file{file.string(), file.parent_path()};
  Origins origins;
  std::vector<fs::path> chain{fs::absolute(file).lexically_normal()};
  FleetInput fleets;
  applyFile(table, from_file, e, origins, chain, fleets);

  for (const std::string& assignment : overrides) {
    const Origin from_override{fmt::format("{} (--set {})", file.string(), assignment),
                               override_base.empty() ? fs::current_path() : fs::absolute(override_base)};
    const toml::table override_table = parseOverride(assignment, from_override);
    for (const auto& [key, node] : override_table) {
      const std::string name(key.str());
      if (node.is_table()) {
        throw InputError(fmt::format("{}: {}: a table cannot be set", from_override.where, name));
      }
      if (name.rfind(kFleetPrefix, 0) == 0) {
        const std::string rest = name.substr(kFleetPrefix.size());
        const auto dot = rest.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) {
          throw InputError(fmt::format("{}: {}: expected fleet.<name>.<key>", from_override.where, name));
        }
        toml::table value;
        value.insert("v", node);
        fleets.overrides.push_back({rest.substr(0, dot), rest.substr(dot + 1), std::move(value), from_override});
        origins[name] = from_override.where;
        continue;
      }
      applyKey(name, Value(node, from_override, name), from_override, e);
      origins[name] = from_override.where;
    }
  }
  readFleets(fleets, origins, e);
  return resolve(std::move(e), origins);
}

}  // namespace jamlab::config
