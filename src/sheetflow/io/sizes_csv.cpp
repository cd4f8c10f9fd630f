// Diameter-list reader for user-given size distributions.
#include "sheetflow/io/sizes_csv.hpp"

#include "sheetflow/io/csv_number.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sheetflow {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

std::vector<double> read_sizes_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the sizes file");
  std::string line;
  std::size_t line_no = 0, column = std::string::npos;
  std::vector<double> d;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (column == std::string::npos) {
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "diameter_m") column = k;
      if (column == std::string::npos)
        throw std::runtime_error(where + "the header must have a column `diameter_m` (diameters in metres)");
      continue;
    }
    if (column >= cells.size()) throw std::runtime_error(where + "row has no `diameter_m` value");
    const auto v = parse_csv_number(cells[column]);
    if (!v || !std::isfinite(*v) || *v <= 0.0)
      throw std::runtime_error(where + "`" + cells[column] + "` is not a positive finite diameter in metres");
    d.push_back(*v);
  }
  if (d.empty()) throw std::runtime_error(path + ": no diameters found (need a `diameter_m` header and rows)");
  return d;
}

}  // namespace sheetflow
