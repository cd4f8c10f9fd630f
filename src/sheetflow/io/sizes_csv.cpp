// Diameter-list reader for user-given size distributions.
#include "sheetflow/io/sizes_csv.hpp"

#include <stdexcept>

#include "sheetflow/io/csv_columns.hpp"

namespace sheetflow {

std::vector<double> read_sizes_csv(const std::string& path) {
  auto d = std::move(read_csv_columns(path, {"diameter_m"}, "sizes file", [](double v) { return v > 0.0; },
                                      "positive finite diameter in metres")
                         .front());
  if (d.empty()) throw std::runtime_error(path + ": no diameters found (need a `diameter_m` header and rows)");
  return d;
}

}  // namespace sheetflow
