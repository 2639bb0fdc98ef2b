#include "sweep/run_names.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "common/errors.hpp"

namespace jamlab::sweep {
namespace {

// "circuit.robots" → "robots"; "fleet.av.control" → "av.control".
std::string shortKey(const std::string& key) {
  const std::string last = key.substr(key.rfind('.') + 1);
  if (key.rfind("fleet.", 0) != 0) return last;
  const auto name_end = key.find('.', 6);
  return name_end == std::string::npos ? last : key.substr(6, name_end - 6) + "." + last;
}

// Letters, digits, '.' and '-' kept, quotes dropped, anything else '-'; runs of dots made one,
// so that no name holds "..".
std::string safeText(const std::string& text) {
  std::string safe;
  for (char c : text) {
    if (c == '"' || c == '\'') continue;
    const char kept = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '-';
    if (kept == '.' && !safe.empty() && safe.back() == '.') continue;
    safe += kept;
  }
  return safe;
}

// Each ':'-separated part that is a path shown as its file's stem:
// "plugin:../laws/cth.so" → "plugin-cth", "python:laws/fs.py:FollowerStopper" → "python-fs-FollowerStopper".
std::string shortValue(const std::string& value) {
  std::string shown;
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = value.find(':', start);
    std::string part = value.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (part.find('/') != std::string::npos) part = std::filesystem::path(part).stem().string();
    shown += (shown.empty() ? "" : ":") + part;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return safeText(shown);
}

bool distinct(const std::vector<std::string>& texts) { return std::set<std::string>(texts.begin(), texts.end()).size() == texts.size(); }

}  // namespace

std::vector<std::vector<std::string>> runNameParts(const std::vector<std::string>& axes,
                                                   const std::vector<std::vector<std::string>>& values) {
  std::vector<std::string> keys;
  for (const std::string& axis : axes) keys.push_back(shortKey(axis));
  if (!distinct(keys)) keys = axes;  // e.g. two fleets' law.x under one fleet name is impossible, two sections' x is not
  std::vector<std::vector<std::string>> parts(axes.size());
  for (std::size_t a = 0; a < axes.size(); ++a) {
    std::vector<std::string> shown;
    for (const std::string& v : values[a]) shown.push_back(shortValue(v));
    if (!distinct(shown)) {
      shown.clear();
      for (const std::string& v : values[a]) shown.push_back(safeText(v));
    }
    for (std::size_t i = 0; i < shown.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (shown[i] == shown[j]) {
          throw InputError(fmt::format("{}: the values {} and {} would share the run directory {}={}", axes[a],
                                       values[a][j], values[a][i], keys[a], shown[i]));
        }
      }
      parts[a].push_back(keys[a] + "=" + shown[i]);
    }
  }
  return parts;
}

}  // namespace jamlab::sweep
