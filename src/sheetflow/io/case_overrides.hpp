// One key of a case's TOML set by its dotted path ("material.friction", "grains.0.count"): how a sweep makes
// its cases from a base case. What the key means is left to the case reader, which checks the result.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

namespace sheetflow {

// The segments of a dotted key; throws std::invalid_argument for an empty one ("a..b", ".a").
std::vector<std::string> split_case_key(const std::string& dotted);

// Sets `dotted` in `root` to a copy of `value`. Tables on the way are created when missing; a whole-number
// segment indexes an array, which must already hold that element (a sweep varies the base case's groups, it
// does not invent them). Throws std::invalid_argument saying which segment does not fit the case.
void set_case_key(toml::table& root, const std::string& dotted, const toml::node& value);

// The value at `dotted`, or nullptr when the case has none.
const toml::node* find_case_key(const toml::table& root, const std::string& dotted);

}  // namespace sheetflow
