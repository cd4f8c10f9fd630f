// Li & Sawamoto (1995) mixing length, integrated slab by slab from the wall up (SPEC §4).
#include "sheetflow/fluid/mixing_length.hpp"

#include <stdexcept>
#include <string>

namespace sheetflow {

void li_sawamoto_mixing_length(std::span<const double> concentration, double slab_thickness_m, double von_karman,
                               double packed_concentration, std::span<double> mixing_length_m) {
  const std::size_t n = concentration.size();
  if (mixing_length_m.size() != n + 1) {
    throw std::invalid_argument("li_sawamoto_mixing_length: " + std::to_string(n) + " slabs have " +
                                std::to_string(n + 1) + " faces, but the output has " +
                                std::to_string(mixing_length_m.size()));
  }
  // Slabs 0 … first_open − 1 count as packed: the highest slab with c ≥ c_max and everything below it.
  std::size_t first_open = 0;
  for (std::size_t k = n; k-- > 0;) {
    if (concentration[k] >= packed_concentration) {
      first_open = k + 1;
      break;
    }
  }
  double l = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mixing_length_m[k] = l;
    if (k >= first_open) {
      l += von_karman * slab_thickness_m * (packed_concentration - concentration[k]) / packed_concentration;
    }
  }
  mixing_length_m[n] = l;
}

}  // namespace sheetflow
