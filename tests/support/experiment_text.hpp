#pragma once
// An experiment file written by a test and loaded as `jamlab run` loads it.

#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/experiment.hpp"
#include "support/files.hpp"

namespace jamlab::testing {

// `text` as the experiment file x.toml in `dir`, loaded with `overrides`.
inline config::Experiment loadText(const ScratchDirectory& dir, const std::string& text,
                                   const std::vector<std::string>& overrides = {}) {
  writeFile(dir / "x.toml", text);
  return config::loadExperiment(dir / "x.toml", overrides);
}

// The InputError's message loading `text` gives ("" if none).
inline std::string loadError(const ScratchDirectory& dir, const std::string& text,
                             const std::vector<std::string>& overrides = {}) {
  try {
    loadText(dir, text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace jamlab::testing
