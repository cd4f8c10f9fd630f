// Named-column CSV reader shared by the size-distribution and free-stream files.
#include "sheetflow/io/csv_columns.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sheetflow/io/csv_number.hpp"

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

std::vector<std::vector<double>> read_csv_columns(const std::string& path, const std::vector<std::string>& names,
                                                  const std::string& what, bool (*accept)(double),
                                                  const std::string& expected, std::vector<std::size_t>* row_lines) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what);
  // A folder opens as a stream that fails on its first read; say so rather than "no rows".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": cannot read the " + what + ": it is a folder");
  if (row_lines) row_lines->clear();
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::size_t> index;
  std::vector<std::vector<double>> columns(names.size());
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (index.empty()) {
      for (const auto& name : names) {
        std::size_t k = 0;
        while (k < cells.size() && cells[k] != name) ++k;
        if (k == cells.size()) throw std::runtime_error(where + "the header of the " + what + " must have a column `" + name + "`");
        index.push_back(k);
      }
      continue;
    }
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (index[c] >= cells.size()) throw std::runtime_error(where + "row has no `" + names[c] + "` value");
      const auto v = parse_csv_number(cells[index[c]]);
      if (!v || !std::isfinite(*v) || (accept && !accept(*v)))
        throw std::runtime_error(where + "`" + cells[index[c]] + "` is not a " + expected +
                                 (names.size() > 1 ? " (column `" + names[c] + "`)" : ""));
      columns[c].push_back(*v);
    }
    if (row_lines) row_lines->push_back(line_no);
  }
  if (in.bad())
    throw std::runtime_error(path + ": cannot read the " + what + " (read error after line " + std::to_string(line_no) +
                             ")");
  return columns;
}

}  // namespace sheetflow
