// The grains' solid volume flux: sum of V_i v_i over the mobile bodies (m^3 m/s); divided by the plan area, the
// volumetric transport rate per unit width q(t) (SPEC §7).
#pragma once

#include <cstddef>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// Over bodies [begin, end), in index order.
inline Vec3 solid_volume_flux(const Bodies& b, std::size_t begin, std::size_t end) {
  Vec3 sum{};
  for (std::size_t i = begin; i < end; ++i)
    if (!b.frozen(i)) sum += b.volume[i] * b.velocity[i];
  return sum;
}

}  // namespace sheetflow
