// Mixing length of Li & Sawamoto (1995) on the faces of the fluid column (SPEC §4), as used by Maurin et al.
// (2015, Phys. Fluids 27, 113302): turbulence is damped by the grains and absent inside the packed bed.
#pragma once

#include <span>

namespace sheetflow {

// l_j = κ ∫₀^{z_j} (c_max − c)/c_max dz′ on the faces z_j = j Δz, j = 0 … N, for the slab concentrations
// c_0 … c_{N-1} (piecewise constant over each slab). c is taken as c_max in and below the highest slab whose
// c ≥ c_max (no turbulence inside the packed bed), so every slab above it has c < c_max and l never falls.
// l_0 = 0 on the wall face. `mixing_length_m` must have length N + 1 (throws std::invalid_argument if not).
void li_sawamoto_mixing_length(std::span<const double> concentration, double slab_thickness_m, double von_karman,
                               double packed_concentration, std::span<double> mixing_length_m);

}  // namespace sheetflow
