#pragma once
// TOML input shared by the experiment and sweep loaders.

#include <fmt/format.h>

#include <filesystem>
#include <string_view>

#include <toml++/toml.h>

#include "common/errors.hpp"

namespace jamlab::config {

// Parses TOML text; a syntax error becomes an InputError "<source>:<line>:<column>: <what>".
inline toml::table parseToml(std::string_view text, const std::filesystem::path& source) {
  try {
    return toml::parse(text, source.string());
  } catch (const toml::parse_error& error) {
    throw InputError(fmt::format("{}:{}:{}: {}", source.string(), error.source().begin.line,
                                 error.source().begin.column, error.description()));
  }
}

}  // namespace jamlab::config
