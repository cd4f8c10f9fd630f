// Body force of gravity: the first force of a step.
#pragma once

#include <cstddef>

#include "sheetflow/parallel/body_split.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Sets the force of bodies [begin, end) to M g (mobile) or zero (fixed) and their torques to zero (one pass
// instead of zeroing and adding), on the calling thread (a thread's part inside a parallel region).
inline void start_forces_with_gravity_range(World& w, std::size_t begin, std::size_t end) {
  auto& b = w.bodies;
  const Vec3 g = w.gravity;
  for (std::size_t i = begin; i < end; ++i) {
    b.force[i] = b.inv_mass[i] != 0.0 ? g * b.mass[i] : Vec3{};
    b.torque[i] = Vec3{};
  }
}

// Every body, threaded with the same split of the bodies as the integrator (`split`, else even), so that each
// thread's bodies stay in its own core's cache.
inline void start_forces_with_gravity(World& w, int threads = 1, const BodySplit* split = nullptr) {
  const std::size_t n = w.bodies.size();
  on_each_thread(threads, [&](const ThreadPart me) {
    start_forces_with_gravity_range(w, part_begin(split, me, n), part_end(split, me, n));
  });
}

}  // namespace sheetflow
