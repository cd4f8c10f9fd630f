// Run-time guard: finds the first body whose state is not finite.
#pragma once

#include <optional>
#include <string>

#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Returns a description of the first NaN/Inf in any body's position, velocity or angular momentum.
std::optional<std::string> find_non_finite_state(const World& world);

// Limits of a sound state, checked at output times; past any of them the run is going wrong and stops.
struct SoundStateLimits {
  double max_overlap_over_d = 0.2;  // the largest contact overlap over the smaller ball's diameter
  double max_speed_m_per_s = 100.0; // any mobile body (grains in these flows move at ~1 m/s)
};

// The non-finite check (bodies, then the fluid column's slab velocities), then: a contact overlap above the limit (soft contacts or too long a step), a
// mobile body below the box floor (tunnelled through the base) or above its top, or one faster than the
// limit (energy blowing up). The description names the step, time, body and the likely cause.
std::optional<std::string> find_unsound_state(const Simulation& sim, const SoundStateLimits& limits = {});

}  // namespace sheetflow
