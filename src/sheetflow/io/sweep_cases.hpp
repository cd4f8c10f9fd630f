// A sweep expanded into its cases: [set], each [[vary]] axis and the seed applied to the base case's TOML,
// each case read back through the case reader so that a bad key or value is refused before any case runs.
#pragma once

#include <toml++/toml.h>

#include <string>

#include "sheetflow/io/sweep_file.hpp"
#include "sheetflow/io/sweep_plan.hpp"

namespace sheetflow {

// Throws CaseError naming the sweep file, the case and its parameters, and what the case reader refused.
SweepPlan expand_sweep(const SweepSpec& spec);

// A sweep value as text, in case names and sweep.csv: numbers in their shortest form, strings as written,
// booleans true/false, lists with their elements joined by "+".
std::string sweep_value_text(const toml::node& value);

}  // namespace sheetflow
