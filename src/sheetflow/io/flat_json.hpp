// The scalar values of a JSON document (a run's summary.json) flattened to (path, text) pairs in document
// order, for tables: {"first_half": {"n": 4}} gives ("first_half_n", "4"). Numbers keep their text exactly.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace sheetflow {

// Strings are unescaped, true/false kept as words, null as an empty text, list elements indexed
// ("a_0", "a_1"). Throws std::runtime_error naming `source` on malformed JSON.
std::vector<std::pair<std::string, std::string>> flat_json(const std::string& text, const std::string& source);

}  // namespace sheetflow
