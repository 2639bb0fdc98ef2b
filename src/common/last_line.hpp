#pragma once
// The last non-empty line of a text file (a worker's log, sumo-gui's output): where a
// program that gave up says why. Empty if there is none or the file cannot be read.

#include <filesystem>
#include <fstream>
#include <string>

namespace jamlab {

inline std::string lastLine(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace jamlab
