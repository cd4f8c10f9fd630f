// Body force of gravity: the first force of a step.
#pragma once

#include <cstddef>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Sets every mobile body's force to M g and every torque to zero (one pass instead of zeroing and adding).
// Threaded with the same static split of the bodies as the integrator, so that each thread's bodies stay in
// its own core's cache.
inline void start_forces_with_gravity(World& w, int threads = 1) {
  auto& b = w.bodies;
  const auto n = static_cast<std::ptrdiff_t>(b.size());
  const Vec3 g = w.gravity;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    b.force[i] = b.inv_mass[i] != 0.0 ? g * b.mass[i] : Vec3{};
    b.torque[i] = Vec3{};
  }
}

}  // namespace sheetflow
