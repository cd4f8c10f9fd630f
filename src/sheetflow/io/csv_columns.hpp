// Reads named numeric columns of a CSV file (grain sizes, free-stream series): header row, one value per cell.
#pragma once

#include <string>
#include <vector>

namespace sheetflow {

// The columns `names` (in that order) of every data row; blank lines and lines starting with '#' are
// skipped; other columns are ignored; an empty file gives empty columns. `what` names the file's purpose in
// errors. Every value must be finite and pass `accept` (if given), else std::runtime_error names the file,
// line and value: "`v` is not a <expected>". A folder, or a file that cannot be read to its end, is refused
// as "cannot read the <what>". `row_lines`, if given, receives the file line (from 1) of every data row.
std::vector<std::vector<double>> read_csv_columns(const std::string& path, const std::vector<std::string>& names,
                                                  const std::string& what, bool (*accept)(double) = nullptr,
                                                  const std::string& expected = "finite number",
                                                  std::vector<std::size_t>* row_lines = nullptr);

}  // namespace sheetflow
