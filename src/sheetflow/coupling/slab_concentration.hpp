// Solid concentration of each fluid slab from the grains (SPEC §4): the paper's centre-of-mass rule, or
// volume-slice averaging of every ball.
#pragma once

#include <span>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

enum class ConcentrationRule {
  centre_of_mass,  // a body's whole volume counts in the slab holding its CM (the paper's rule)
  volume_slice,    // each ball's volume is split over the slabs its sphere crosses
};

// Slab index of height z (m) in a column of `slabs` slabs of thickness dz: clamped to [0, slabs − 1], so
// grains above the top use the top slab.
std::size_t slab_of(double z_m, double dz_m, std::size_t slabs);

// c_k = Σ V / (A Δz) over every body, mobile or fixed (fixed balls are bed too). With volume_slice, a body's
// volume V is shared out in proportion to the slice volumes of its balls (the overlap lens of a composite is
// thus counted once in total). Writes one value per slab into c.
void slab_concentration(const World& w, double dz_m, ConcentrationRule rule, std::span<double> c);

// Adds the contributions of bodies [begin, end) to c (not cleared first): one thread's part of the sum.
void add_slab_concentration(const World& w, double dz_m, ConcentrationRule rule, std::size_t begin, std::size_t end,
                            std::span<double> c);

}  // namespace sheetflow
