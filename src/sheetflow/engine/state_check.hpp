// Run-time guard: finds the first body whose state is not finite.
#pragma once

#include <optional>
#include <string>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Returns a description of the first NaN/Inf in any body's position, velocity or angular momentum.
std::optional<std::string> find_non_finite_state(const World& world);

}  // namespace sheetflow
