// Strict CSV number parsing shared by the state, sizes and result-table readers.
#include "sheetflow/io/csv_number.hpp"

#include <exception>

namespace sheetflow {

std::optional<double> parse_csv_number(const std::string& cell) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != cell.size()) return std::nullopt;
  return v;
}

}  // namespace sheetflow
