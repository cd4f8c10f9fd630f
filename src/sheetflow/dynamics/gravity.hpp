// Body force of gravity: the first force of a step.
#pragma once

#include <cstddef>

#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Sets every mobile body's force to M g and every torque to zero (one pass instead of zeroing and adding).
// Threaded with the same split of the bodies as the integrator (`split`, else even), so that each thread's
// bodies stay in its own core's cache.
inline void start_forces_with_gravity(World& w, int threads = 1, const BodySplit* split = nullptr) {
  auto& b = w.bodies;
  const std::size_t n = b.size();
  const Vec3 g = w.gravity;
  on_each_thread(threads, [&](const ThreadPart me) {
    const std::size_t end = part_end(split, me, n);
    for (std::size_t i = part_begin(split, me, n); i < end; ++i) {
      b.force[i] = b.inv_mass[i] != 0.0 ? g * b.mass[i] : Vec3{};
      b.torque[i] = Vec3{};
    }
  });
}

}  // namespace sheetflow
