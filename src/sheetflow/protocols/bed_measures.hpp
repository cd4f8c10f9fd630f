// What a sheet-flow bed is doing at one instant (SPEC §7): the transport rate, the bed surface and the
// sheet layer, and the grains' velocity per fluid slab.
#pragma once

#include <vector>

#include "sheetflow/world/world.hpp"

namespace sheetflow {

// q = (1/A) Σ V_p u_{s,x} over the mobile bodies: volume transport per unit width, m²/s (SPEC §7), from their
// solid volume flux Σ V_p u_p (m³ m/s: world/solid_volume_flux.hpp, or Simulation::solid_volume_flux) and the box's
// plan area A.
double transport_rate_m2_per_s(const Vec3& solid_volume_flux, const Box& box);

struct BedLevels {
  double bed_surface_m = 0.0;     // top of the highest bin with c ≥ bed_concentration
  double sheet_top_m = 0.0;       // highest bin top with c ≥ sheet_concentration
  double sheet_bottom_m = 0.0;    // lowest bin centre whose grains move faster than moving_fraction |U∞|
  double sheet_thickness_m() const { return sheet_top_m - sheet_bottom_m; }
};

struct BedLevelSettings {
  double bin_m = 0.25e-3;
  double sheet_concentration = 0.08;
  double bed_concentration = 0.3;
  double moving_fraction = 0.05;
};

// From volume-slice concentrations and volume-weighted mean grain x-velocities in bins of bin_m up to the
// box top. The lower edge (the erosion depth) uses |U∞| (m/s); with |U∞| below 5 % of `velocity_scale`
// (near flow reversal) the speed threshold uses 5 % of the scale instead.
BedLevels bed_levels(const World& w, const BedLevelSettings& s, double free_stream_m_per_s, double velocity_scale);

// Volume-weighted mean x-velocity of the mobile grains whose CM lies in each slab of dz (0 where none), m/s.
std::vector<double> grain_velocity_per_slab(const World& w, double dz_m, std::size_t slabs);

}  // namespace sheetflow
