// Shared by the benchmarks: how quiet a settled bed is.
#pragma once

#include "sheetflow/engine/simulation.hpp"

namespace sheetflow::bench {

// Mean kinetic energy per mobile body in units of m g d (m the mean body mass, d = 1.1 mm).
inline double kinetic_energy_ratio(const Simulation& sim) {
  const auto& b = sim.world().bodies;
  double mass = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b.frozen(i)) mass += b.mass[i];
  }
  const Energies e = sim.energies();
  return (e.translational + e.rotational) / (mass * 9.81 * 1.1e-3);
}

}  // namespace sheetflow::bench
