#pragma once
// The last non-empty line of a text file (a worker's log, sumo-gui's output): where a
// program that gave up says why. Empty if there is none or the file cannot be read.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace jamlab {

// Lines starting with `except_starting_with` (when given) do not count.
inline std::string lastLine(const std::filesystem::path& file, std::string_view except_starting_with = {}) {
  std::ifstream in(file);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty() && (except_starting_with.empty() || line.rfind(except_starting_with, 0) != 0)) last = line;
  }
  return last;
}

}  // namespace jamlab
