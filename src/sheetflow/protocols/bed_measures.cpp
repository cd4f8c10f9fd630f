// Transport rate and bed levels from the grains.
#include "sheetflow/protocols/bed_measures.hpp"

#include <algorithm>
#include <cmath>

#include "sheetflow/coupling/slab_concentration.hpp"

namespace sheetflow {

double transport_rate_m2_per_s(const Vec3& solid_volume_flux, const Box& box) {
  return solid_volume_flux.x / box.plan_area();
}

BedLevels bed_levels(const World& w, const BedLevelSettings& s, double u_inf, double scale) {
  const auto n = static_cast<std::size_t>(std::ceil(w.box.hi.z / s.bin_m));
  std::vector<double> c(n);
  slab_concentration(w, s.bin_m, ConcentrationRule::volume_slice, c);
  std::vector<double> volume(n, 0.0), momentum(n, 0.0);
  const Bodies& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    const std::size_t k = slab_of(b.position[i].z, s.bin_m, n);
    volume[k] += b.volume[i];
    momentum[k] += b.volume[i] * b.velocity[i].x;
  }
  BedLevels l;
  for (std::size_t k = 0; k < n; ++k) {
    const double top = static_cast<double>(k + 1) * s.bin_m;
    if (c[k] >= s.sheet_concentration) l.sheet_top_m = top;
    if (c[k] >= s.bed_concentration) l.bed_surface_m = top;
  }
  const double threshold = s.moving_fraction * std::max(std::abs(u_inf), 0.05 * scale);
  l.sheet_bottom_m = l.sheet_top_m;
  for (std::size_t k = 0; k < n; ++k) {
    if (volume[k] > 0.0 && std::abs(momentum[k] / volume[k]) > threshold) {
      l.sheet_bottom_m = std::min(l.sheet_top_m, (static_cast<double>(k) + 0.5) * s.bin_m);
      break;
    }
  }
  return l;
}

std::vector<double> grain_velocity_per_slab(const World& w, double dz, std::size_t slabs) {
  std::vector<double> volume(slabs, 0.0), momentum(slabs, 0.0);
  const Bodies& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.frozen(i)) continue;
    const std::size_t k = slab_of(b.position[i].z, dz, slabs);
    volume[k] += b.volume[i];
    momentum[k] += b.volume[i] * b.velocity[i].x;
  }
  for (std::size_t k = 0; k < slabs; ++k) momentum[k] = volume[k] > 0.0 ? momentum[k] / volume[k] : 0.0;
  return momentum;
}

}  // namespace sheetflow
