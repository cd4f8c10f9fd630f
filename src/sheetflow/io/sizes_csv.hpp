// Reads a list of grain diameters (m) from a CSV file with a `diameter_m` column.
#pragma once

#include <string>
#include <vector>

namespace sheetflow {

// One positive, finite diameter per data row; blank lines and lines starting with '#' are skipped.
// Throws std::runtime_error naming the file and line of the first bad value.
std::vector<double> read_sizes_csv(const std::string& path);

}  // namespace sheetflow
