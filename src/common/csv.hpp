#pragma once
// jamlab's CSV (trajectories.csv, results.csv; docs/file-formats.md): cells separated by
// commas, a cell holding a comma, a quote or a line break in double quotes with its quotes
// doubled (RFC 4180). The one cell writer and the one cell reader.

#include <string>
#include <vector>

namespace jamlab {

// `text` as one cell: quoted only where it must be.
inline std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The cells of one line, unquoted, an empty last cell included; a '\r' outside quotes is
// dropped (a file with CRLF line ends).
inline std::vector<std::string> csvCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cell += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(std::move(cell));
  return cells;
}

}  // namespace jamlab
