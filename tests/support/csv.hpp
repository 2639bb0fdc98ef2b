#pragma once
// jamlab's CSV files in tests, read with the one cell reader (common/csv.hpp): columns by
// their header names, results.csv without the column no two sweeps share, and splitting a
// cell that holds a list.

#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/csv.hpp"

namespace jamlab::testing {

// The parts of `text` between separators, an empty last part included (getline alone
// drops the one after a trailing separator).
inline std::vector<std::string> splitOn(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

// Each column's index by its name in a CSV header line.
inline std::map<std::string, std::size_t> columnsOf(const std::string& header) {
  std::map<std::string, std::size_t> column;
  const std::vector<std::string> names = jamlab::csvCells(header);
  for (std::size_t k = 0; k < names.size(); ++k) column[names[k]] = k;
  return column;
}

// results.csv without its wall_time column, the one column that differs between two sweeps
// of the same runs (the cells before it hold no commas). Unchanged without that column.
inline std::string withoutWallTime(const std::string& csv) {
  const std::string header = csv.substr(0, csv.find('\n'));
  std::size_t column = 0, from = 0;
  for (std::size_t comma = header.find(','); header.substr(from, comma - from) != "wall_time"; comma = header.find(',', from)) {
    if (comma == std::string::npos) return csv;
    from = comma + 1;
    ++column;
  }
  std::string kept;
  std::size_t start = 0;
  for (std::size_t end = csv.find('\n'); end != std::string::npos; end = csv.find('\n', start)) {
    const std::string line = csv.substr(start, end - start);
    std::size_t cell = 0;
    for (std::size_t k = 0; k < column; ++k) cell = line.find(',', cell) + 1;
    kept += line.substr(0, cell) + line.substr(line.find(',', cell) + 1) + "\n";
    start = end + 1;
  }
  return kept;
}

}  // namespace jamlab::testing
