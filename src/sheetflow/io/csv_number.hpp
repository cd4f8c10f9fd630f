// Strict parsing of one CSV cell as a number: the whole cell must be the number (no trailing text).
#pragma once

#include <optional>
#include <string>

namespace sheetflow {

// The value of `cell` (may be inf or nan: callers decide), or nullopt if it is empty or not wholly a number.
std::optional<double> parse_csv_number(const std::string& cell);

}  // namespace sheetflow
