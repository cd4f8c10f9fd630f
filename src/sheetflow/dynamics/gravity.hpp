// Body force of gravity: adds M g to every mobile body.
#pragma once

#include "sheetflow/world/world.hpp"

namespace sheetflow {

inline void add_gravity(World& w) {
  auto& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.inv_mass[i] != 0.0) b.force[i] += w.gravity * b.mass[i];
  }
}

}  // namespace sheetflow
