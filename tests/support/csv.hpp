#pragma once
// jamlab's CSV files in tests, read with the one cell reader (common/csv.hpp): a whole file
// as a table whose cells are found by their column's name (the tests' one reader of
// trajectories.csv, results.csv and tasks.csv), results.csv without the column no two sweeps
// share, and splitting a cell that holds a list.

#include <cstddef>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "support/files.hpp"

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

// A CSV file jamlab wrote: its header line and its rows of cells, each cell found by its
// column's name, so that a test says which columns it checks rather than counting them.
class CsvTable {
 public:
  explicit CsvTable(const std::filesystem::path& path) {
    std::istringstream in(readFile(path));
    std::getline(in, header_);
    column_ = columnsOf(header_);
    for (std::string line; std::getline(in, line);) rows_.push_back(jamlab::csvCells(line));
  }

  const std::string& header() const { return header_; }
  std::size_t size() const { return rows_.size(); }
  std::size_t columns() const { return column_.size(); }
  bool hasColumn(const std::string& name) const { return column_.count(name) > 0; }
  const std::vector<std::string>& cells(std::size_t row) const { return rows_.at(row); }

  // The cell of `row` under column `name`; throws std::out_of_range (the test fails) for a
  // column the file does not have or a row shorter than the header.
  const std::string& text(std::size_t row, const std::string& name) const {
    const auto column = column_.find(name);
    if (column == column_.end()) throw std::out_of_range("no column '" + name + "' in: " + header_);
    return rows_.at(row).at(column->second);
  }
  // The cell as a number; an empty cell throws std::invalid_argument, unless `empty` is given,
  // which it then stands for.
  double number(std::size_t row, const std::string& name) const { return std::stod(text(row, name)); }
  double number(std::size_t row, const std::string& name, double empty) const {
    const std::string& cell = text(row, name);
    return cell.empty() ? empty : std::stod(cell);
  }
  int integer(std::size_t row, const std::string& name) const { return std::stoi(text(row, name)); }
  int integer(std::size_t row, const std::string& name, int empty) const {
    const std::string& cell = text(row, name);
    return cell.empty() ? empty : std::stoi(cell);
  }

 private:
  std::string header_;
  std::map<std::string, std::size_t> column_;
  std::vector<std::vector<std::string>> rows_;
};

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
